find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and physics tests of the library (one executable, discovered by CTest).
add_executable(wearsim_tests
  test_kernels.cpp
  test_grid.cpp
  test_shape_lattice.cpp
  test_shapes.cpp
  test_surface_mesh.cpp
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
  test_resolution_limit.cpp
  test_half_space.cpp
  test_bad_corpus.cpp
  test_stream.cpp
  test_tube_stream.cpp
  test_shape_stream.cpp
  test_rigid_body.cpp
  test_clump.cpp
  test_build_up.cpp
  test_shape_build_up.cpp
  test_erosion_laws.cpp
  test_adaptive_dt.cpp
  test_stl.cpp
  test_mesh_impact.cpp
  test_mesh_lattice.cpp
  test_height_map.cpp
  test_shape_clump.cpp)
target_link_libraries(wearsim_tests PRIVATE wearsim::wearsim wearsim_internal GTest::gtest_main)
target_compile_options(wearsim_tests PRIVATE ${WEARSIM_CODEGEN_FLAGS})  # the library's (WEARSIM_ARCH)
target_compile_definitions(wearsim_tests PRIVATE
  WEARSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WEARSIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
# CTest labels (README, "Tests"): every test has one of unit, integration, validation (the
# library's tests, here), cli, sweep, vtk, python, tools, install, isa, bench, golden (the
# others' directories); labels.every_test_has_one checks it.
#   unit         one piece on its own: kernels, lattice, scene files, texts, closed forms (seconds)
#   integration  runs of the engine on small cases: step loops, protocols, saved states, guards;
#                any suite not listed below is one
#   validation   against references and over matrices: the LAMMPS anchors, the paper's claims,
#                the stability matrices, accuracy ladders (the slow ones; run once in CI)
# Entries are gtest suites (Suite matches Suite.*, */Suite.* and Suite/*) or test patterns.
set(WEARSIM_UNIT_TESTS Kernels Simd Lattice GridVsBruteForce HertzClosedForm text RigidBody
  HalfSpace scene_units scene_file scene_overrides scene_validate scene_echo scene_output
  scene_kind sweep_spec sweep_plan sweep_aims BadCorpus LammpsAnchorData ErosionLaws
  AdaptiveStepKernel Stl MeshSites MeshLatticeSites HeightMapFile ResolutionLimitRule)
set(WEARSIM_VALIDATION_TESTS LammpsAnchor LammpsClump ScratchAnchor ScratchLoads Fig4Ratio
  Fig5Oblique sweep_paper_claims StabilityMatrix SampledStabilityMatrix
  AutoStepOnTheStabilityMatrix ResolutionLadder ResolutionLimitLadder AutoTimeStep
  HalfSpaceImpact.ElasticPlasticImpactAgainstThornton AdaptiveDtOnShapes)
# Of those, run as integration: the one matrix case that stops with the passed-through guard
# (on the lattice) and the half-space's depth guard, which no other test reaches (milliseconds).
set(WEARSIM_VALIDATION_EXCEPT */StabilityMatrix.*/V_1000_E_1GPa)
function(wearsim_gtest_filter out)
  set(patterns "")
  foreach(p ${ARGN})
    if(p MATCHES "[.*]")
      list(APPEND patterns "${p}")
    else()
      list(APPEND patterns "${p}.*" "*/${p}.*" "${p}/*")
    endif()
  endforeach()
  list(JOIN patterns ":" joined)
  set(${out} "${joined}" PARENT_SCOPE)
endfunction()
wearsim_gtest_filter(unit_filter ${WEARSIM_UNIT_TESTS})
wearsim_gtest_filter(validation_filter ${WEARSIM_VALIDATION_TESTS})
wearsim_gtest_filter(except_filter ${WEARSIM_VALIDATION_EXCEPT})
foreach(part unit validation integration except)
  if(part STREQUAL "unit")
    set(filter "${unit_filter}")
    set(label unit)
  elseif(part STREQUAL "validation")
    set(filter "${validation_filter}-${except_filter}")
    set(label validation)
  elseif(part STREQUAL "integration")
    set(filter "*-${unit_filter}:${validation_filter}")
    set(label integration)
  else()
    set(filter "${except_filter}")
    set(label integration)
  endif()
  gtest_discover_tests(wearsim_tests TEST_FILTER "${filter}" DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${label} TIMEOUT 1200)
endforeach()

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

# Every test has a label (the table above); a test added without one fails this.
add_test(NAME labels.every_test_has_one
  COMMAND ${CMAKE_COMMAND} -DCTEST=${CMAKE_CTEST_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_labels.cmake)
set_tests_properties(labels.every_test_has_one PROPERTIES LABELS unit TIMEOUT 60)
