# Embedding test: install the built library into a prefix inside the build tree, then configure,
# build and run a separate tiny project (consumer/) that finds it with
# find_package(wearsim CONFIG REQUIRED) and runs an impact through the public API.
# The library is built before CTest runs (the full build), so no build fixture is needed.
add_test(NAME install_and_find_package
  COMMAND ${CMAKE_COMMAND}
    "-DWEARSIM_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "-DINSTALL_PREFIX=${CMAKE_CURRENT_BINARY_DIR}/prefix"
    "-DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer"
    "-DCONSUMER_BINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-build"
    "-DCONFIG=$<CONFIG>"
    "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DGENERATOR=${CMAKE_GENERATOR}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/install_and_find_package.cmake")
set_tests_properties(install_and_find_package PROPERTIES
  LABELS install
  TIMEOUT 600)
