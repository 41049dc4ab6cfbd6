# Results against the instruction set (WEARSIM_ARCH). wearsim_isa_results writes the key
# results of a few impacts and a small scratch study at full precision. Given
# -DWEARSIM_ISA_REFERENCE=<the wearsim_isa_results of another build>, the test
# isa.agrees_with_reference runs both and compares them with compare_isa.py: bit-identical is
# required (the code is double precision with -ffp-contract=off); WEARSIM_ISA_TOLERANCE, a
# relative difference, loosens that if a kernel ever takes a path that rounds differently.
# tools/run_tests.sh does this for an -march=x86-64-v2 build against the native one.
add_executable(wearsim_isa_results isa_results.cpp)
target_link_libraries(wearsim_isa_results PRIVATE wearsim::wearsim)
target_compile_options(wearsim_isa_results PRIVATE -Wall -Wextra)
target_compile_definitions(wearsim_isa_results PRIVATE WEARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

set(WEARSIM_ISA_REFERENCE "" CACHE FILEPATH
  "wearsim_isa_results of another build to compare this build's results with (isa.agrees_with_reference)")
set(WEARSIM_ISA_TOLERANCE "0" CACHE STRING
  "Largest relative difference isa.agrees_with_reference accepts (0: bit-identical)")
if(WEARSIM_ISA_REFERENCE)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME isa.agrees_with_reference
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_isa.py
      --tolerance ${WEARSIM_ISA_TOLERANCE}
      $<TARGET_FILE:wearsim_isa_results> ${WEARSIM_ISA_REFERENCE} ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(isa.agrees_with_reference PROPERTIES LABELS isa TIMEOUT 300)
endif()
