# The VTK files of `wearsim run --vtk` read back by VTK's own readers (Debian python3-vtk9, for
# /usr/bin/python3): check_vtk.py compares every array with surface.csv and history.csv.
find_package(Python3 COMPONENTS Interpreter)
if(NOT TARGET wearsim_cli OR NOT Python3_Interpreter_FOUND)
  message(STATUS "wearsim VTK tests skipped: they need the command line and python3")
  return()
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import vtk" RESULT_VARIABLE WEARSIM_NO_PYVTK
  OUTPUT_QUIET ERROR_QUIET)
if(WEARSIM_NO_PYVTK)
  message(STATUS "wearsim VTK tests skipped: ${Python3_EXECUTABLE} has no vtk module (python3-vtk9)")
  return()
endif()
foreach(check surface half_space series killed stream clump shapes)
  add_test(NAME vtk.${check}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_vtk.py
      $<TARGET_FILE:wearsim_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR} ${check})
  set_tests_properties(vtk.${check} PROPERTIES LABELS "cli;vtk" TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()
