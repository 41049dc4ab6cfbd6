# Micro-benchmarks of the contact and wear kernels, and a whole impact (paper Fig. 5 scene).
# Run: build/bench/wearsim_bench [--benchmark_filter=REGEX]. The whole set takes well under
# a minute. Only a short smoke run is a CTest test (label `bench`).
find_package(benchmark REQUIRED)

add_executable(wearsim_bench bench_kernels.cpp bench_impact.cpp bench_scratch.cpp bench_sweep.cpp)
target_link_libraries(wearsim_bench PRIVATE wearsim::wearsim benchmark::benchmark_main)
target_compile_options(wearsim_bench PRIVATE -Wall -Wextra)
target_compile_definitions(wearsim_bench PRIVATE WEARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # scenes/

if(WEARSIM_BUILD_TESTS)
  add_test(NAME bench_smoke
    COMMAND wearsim_bench --benchmark_min_time=0.01 --benchmark_repetitions=1
            --benchmark_filter=-scratch)
  set_tests_properties(bench_smoke PROPERTIES LABELS bench TIMEOUT 300)
endif()
