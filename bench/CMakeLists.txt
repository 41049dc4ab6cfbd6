# Micro-benchmarks of the contact and wear kernels, and a whole impact (paper Fig. 5 scene).
# Run: build/bench/wearsim_bench [--benchmark_filter=REGEX]. The whole set takes well under
# a minute. Only a short smoke run is a CTest test (label `bench`).
find_package(benchmark REQUIRED)

add_executable(wearsim_bench bench_kernels.cpp bench_simd.cpp bench_impact.cpp bench_scratch.cpp bench_sweep.cpp
  bench_half_space.cpp bench_stream.cpp)
target_link_libraries(wearsim_bench PRIVATE wearsim::wearsim wearsim_internal benchmark::benchmark_main)
target_compile_options(wearsim_bench PRIVATE -Wall -Wextra ${WEARSIM_CODEGEN_FLAGS})  # the library's (WEARSIM_ARCH)
target_compile_definitions(wearsim_bench PRIVATE WEARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # scenes/

# Sweep throughput on 1 and 2 threads and the speedup, a 1000-case Fig. 5 sweep (docs/performance.md, "Sweep throughput"):
# build/bench/wearsim_sweep_scaling [--angles N] [--aims N] [--reps N] [--keep-memory]
add_executable(wearsim_sweep_scaling sweep_scaling.cpp)
target_link_libraries(wearsim_sweep_scaling PRIVATE wearsim::wearsim wearsim_internal)
target_compile_options(wearsim_sweep_scaling PRIVATE -Wall -Wextra)
target_compile_definitions(wearsim_sweep_scaling PRIVATE WEARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A driver for profilers: N impacts of a scene file on one workspace (bench/profile_step.py).
add_executable(wearsim_profile_impact profile_impact.cpp)
target_link_libraries(wearsim_profile_impact PRIVATE wearsim::wearsim wearsim_internal)
target_compile_options(wearsim_profile_impact PRIVATE -Wall -Wextra)

if(WEARSIM_BUILD_TESTS)
  add_test(NAME bench_smoke
    COMMAND wearsim_bench --benchmark_min_time=0.01 --benchmark_repetitions=1
            --benchmark_filter=-scratch|list_skin)  # (list_skin: six fine-lattice impacts, BM_contact_cost covers the path)
  set_tests_properties(bench_smoke PROPERTIES LABELS bench TIMEOUT 300)
  # A 4-case version (2 angles x 2 aims, one repetition), so that the tool keeps working.
  add_test(NAME bench_sweep_scaling_smoke
    COMMAND wearsim_sweep_scaling --angles 2 --aims 2 --reps 1)
  set_tests_properties(bench_sweep_scaling_smoke PROPERTIES LABELS bench TIMEOUT 120)
endif()
