# The include order of the layers (ARCHITECTURE.md, "Layers and their rules"; the order is
# defined once, in layers.toml): every #include of kernels/, engine/ and tools/ against it.
# The self-test injects a bad include of each kind into the tree (in memory) and requires the
# check to report it, so that the check cannot pass by seeing nothing.
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "wearsim layering test skipped: python3 not found")
  return()
endif()
add_test(NAME layering
  COMMAND ${Python3_EXECUTABLE} -B ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py
    --root ${PROJECT_SOURCE_DIR})
add_test(NAME layering.catches_bad_includes
  COMMAND ${Python3_EXECUTABLE} -B ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py
    --root ${PROJECT_SOURCE_DIR} --self-test)
set_tests_properties(layering layering.catches_bad_includes PROPERTIES LABELS unit TIMEOUT 60)
