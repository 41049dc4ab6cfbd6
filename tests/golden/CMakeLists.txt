# Golden outputs (golden.py): every file `wearsim run` and `wearsim sweep` write for the paper
# scenes in both step loops, a clump, the elastic half-space, a stream and a scratch study,
# bit for bit against tests/data/golden/manifest.json.
if(NOT TARGET wearsim_cli)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "wearsim golden test skipped: python3 not found")
  return()
endif()
add_test(NAME golden.outputs
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden.py $<TARGET_FILE:wearsim_cli>)
set_tests_properties(golden.outputs PROPERTIES LABELS golden TIMEOUT 600)
