# labels.every_test_has_one (tests/CMakeLists.txt): lists the tests of BUILD_DIR that carry none
# of the known labels (ctest -N -LE) and fails if there is one.
set(known "^(unit|integration|validation|cli|sweep|vtk|python|tools|install|isa|bench|golden)$")
execute_process(COMMAND ${CTEST} --test-dir ${BUILD_DIR} -N -LE "${known}"
  OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ctest -N failed (${rc}):\n${out}")
endif()
if(NOT out MATCHES "Total Tests: ([0-9]+)")
  message(FATAL_ERROR "no test count in the output of ctest -N:\n${out}")
endif()
if(NOT CMAKE_MATCH_1 EQUAL 0)
  message(FATAL_ERROR "${CMAKE_MATCH_1} tests without a label of ${known} "
    "(tests/CMakeLists.txt, README \"Tests\"):\n${out}")
endif()
message(STATUS "every test has a label")
