# libFuzzer targets (WEARSIM_FUZZ=ON, clang): one executable per input the program reads.
# Run: build-fuzz/tests/fuzz/fuzz_<name> -max_total_time=60 tests/fuzz/corpus/<name>
# (docs/validation.md, "Fuzzing").
foreach(name scene sweep_spec state resume stream_state clump_csv stl)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE wearsim::wearsim wearsim_internal)
  target_compile_definitions(fuzz_${name} PRIVATE WEARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# The seeds that come from a run (saved states, a sweep's results.csv): not a fuzz target.
add_executable(make_fuzz_seeds make_fuzz_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE wearsim::wearsim wearsim_internal)
target_compile_definitions(make_fuzz_seeds PRIVATE WEARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
