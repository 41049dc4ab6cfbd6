find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and physics tests of the library (one executable, discovered by CTest).
add_executable(wearsim_tests
  test_kernels.cpp
  test_grid.cpp
  test_impact_physics.cpp
  test_lammps_anchor.cpp
  test_scene_file.cpp
  test_scratch.cpp
  test_stability.cpp
  test_stability_sampled.cpp
  test_converge.cpp
  test_sweep.cpp
  test_step_loops.cpp
  test_text.cpp
  test_new_law.cpp
  test_simd.cpp
  test_resolution.cpp
  test_half_space.cpp
  test_bad_corpus.cpp
  test_stream.cpp
  test_rigid_body.cpp
  test_clump.cpp)
target_link_libraries(wearsim_tests PRIVATE wearsim::wearsim wearsim_internal GTest::gtest_main)
target_compile_options(wearsim_tests PRIVATE ${WEARSIM_CODEGEN_FLAGS})  # the library's (WEARSIM_ARCH)
target_compile_definitions(wearsim_tests PRIVATE
  WEARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WEARSIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(wearsim_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1200)

# The include order of the layers (tests/layering/layers.toml): no include runs back up.
add_subdirectory(layering)
# Golden outputs of the paper scenes, both loops, clumps, half-space, stream, scratch, sweep.
add_subdirectory(golden)
# Command-line tests: exit status and messages of the real binary (bad input -> status 2).
add_subdirectory(cli)
# `wearsim sweep` and `wearsim plot` through the real binary: threads, signals, resuming, SPECs.
add_subdirectory(sweep)
# VTK files (`wearsim run --vtk`) read back by VTK itself (python3-vtk9).
add_subdirectory(vtk)
# Results against the instruction set: one build's against another's (WEARSIM_ARCH).
add_subdirectory(isa)
# Embedding: build a tiny program against an installed copy with find_package(wearsim CONFIG).
add_subdirectory(install)
# The Python module (tools/python/) against the command line, and installed (pytest).
add_subdirectory(python)
# The study tools (tools/*.py): the erosion study's angle functions and its --quick run.
add_subdirectory(tools)
