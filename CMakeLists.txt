cmake_minimum_required(VERSION 3.22)
project(wearsim VERSION 0.1.0 DESCRIPTION "DEM wear model for impact and scratching" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(WEARSIM_BUILD_TESTS "Build the tests" ON)
option(WEARSIM_BUILD_BENCH "Build the benchmarks" ON)
option(WEARSIM_BUILD_TOOLS "Build the command line" ON)
# The Python module (tools/python/): AUTO builds it when Python 3 (with its headers and numpy)
# and pybind11 are found, ON requires them, OFF leaves it out (the sanitizer, instruction-set and
# fuzz builds of tools/run_tests.sh: an instrumented extension does not load into an interpreter
# that is not). It is part of the front ends: WEARSIM_BUILD_TOOLS=OFF leaves it out too.
set(WEARSIM_BUILD_PYTHON AUTO CACHE STRING "Build the Python module: AUTO, ON or OFF")
set_property(CACHE WEARSIM_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
# libFuzzer targets of every input the program reads (tests/fuzz/): needs clang
# (-DCMAKE_CXX_COMPILER=clang++); the whole build then gets -fsanitize=fuzzer-no-link,address,
# undefined so that the library's code is instrumented. Off: the build is unchanged.
option(WEARSIM_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(WEARSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WEARSIM_FUZZ=ON needs clang (-DCMAKE_CXX_COMPILER=clang++), not "
      "${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g -Wno-pass-failed)
  add_link_options(-fsanitize=address,undefined)
endif()
# Instruction set of the library's code (and of the tests and benchmarks that compile the
# kernels themselves): any -march value the compiler takes: native (the default, this
# machine's), x86-64-v2 (SSE4.2, no AVX), x86-64-v3 (AVX2, FMA), x86-64-v4 (AVX-512), znver3,
# ...; or "" / OFF for the compiler's default (x86-64 for Debian's g++).
# Results do not depend on it (-ffp-contract=off below; checked by tools/run_tests.sh).
set(WEARSIM_ARCH "native" CACHE STRING
  "Instruction set: a -march value (native, x86-64-v2, x86-64-v3, x86-64-v4, ...) or empty/OFF for the compiler default")
set_property(CACHE WEARSIM_ARCH PROPERTY STRINGS native x86-64-v2 x86-64-v3 x86-64-v4 OFF)
# WEARSIM_NATIVE (ON: -march=native, OFF: the compiler default) was the earlier switch. A
# -DWEARSIM_NATIVE=... still works: it sets WEARSIM_ARCH once and is then removed from the cache,
# so a later -DWEARSIM_ARCH=... is not overridden by it.
if(DEFINED WEARSIM_NATIVE)
  if(WEARSIM_NATIVE)
    set(WEARSIM_ARCH "native" CACHE STRING "" FORCE)
  else()
    set(WEARSIM_ARCH "" CACHE STRING "" FORCE)
  endif()
  message(DEPRECATION "WEARSIM_NATIVE=${WEARSIM_NATIVE} is deprecated; use WEARSIM_ARCH "
    "(now \"${WEARSIM_ARCH}\")")
  unset(WEARSIM_NATIVE CACHE)
  unset(WEARSIM_NATIVE)
endif()

# All from Debian 12 packages (tools/install_deps.sh installs them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TBB REQUIRED)
# FFTW (libfftw3-dev): the elastic half-space's convolutions (engine/src/lattice/half_space.cpp). Debian
# ships no CMake package for it, so the library and header are found directly.
find_library(WEARSIM_FFTW3_LIBRARY NAMES fftw3 REQUIRED)
find_path(WEARSIM_FFTW3_INCLUDE_DIR fftw3.h REQUIRED)

include(GNUInstallDirs)

# ---- kernels: header-only pure functions (no I/O, no state) -------------------------------
# Internal: their vector width follows the -march they are compiled with (kernels/simd.hpp), so
# a program built with other flags must not compile them against the library's; they are not
# installed (an embedding program uses the engine's API, wearsim/wearsim.hpp).
add_library(wearsim_kernels INTERFACE)
target_include_directories(wearsim_kernels INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/kernels/include>)
target_compile_features(wearsim_kernels INTERFACE cxx_std_20)
# Without AVX-512, GCC notes (-Wpsabi) that passing the kernels' 64-byte vector values
# (kernels/simd.hpp) by value changes the ABI; they are inline functions compiled with one set
# of flags per program, so the note does not apply (and it is a note per translation unit).
target_compile_options(wearsim_kernels INTERFACE
  $<$<CXX_COMPILER_ID:GNU>:-Wno-psabi>)

# ---- the library: engine (data layout, protocols, scene files, output) + kernels ----------
add_library(wearsim STATIC
  engine/src/model/scene.cpp
  engine/src/model/material.cpp
  engine/src/lattice/surface.cpp
  engine/src/lattice/neighbour_list.cpp
  engine/src/protocols/impact.cpp
  engine/src/protocols/impact_limit.cpp
  engine/src/model/clump.cpp
  engine/src/io/scene_file.cpp
  engine/src/io/output.cpp
  engine/src/io/snapshot.cpp
  engine/src/io/vtk.cpp
  engine/src/studies/sweep.cpp
  engine/src/studies/sweep_spec.cpp
  engine/src/studies/sweep_table.cpp
  engine/src/studies/converge.cpp
  engine/src/protocols/scratch.cpp
  engine/src/io/scratch_output.cpp
  engine/src/state/state.cpp
  engine/src/protocols/stream.cpp
  engine/src/io/stream_output.cpp
  engine/src/protocols/stream_state.cpp
  engine/src/lattice/half_space.cpp
  engine/src/lattice/mesh_sites.cpp
  engine/src/lattice/mesh_target.cpp
  engine/src/lattice/height_map.cpp
  engine/src/io/stl.cpp
  engine/src/io/height_map.cpp)
add_library(wearsim::wearsim ALIAS wearsim)
target_include_directories(wearsim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/engine/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The engine's internal headers (engine/src: the step loops, the working set, text and table
# helpers): for the project's own front ends, tests and benchmarks, never installed.
add_library(wearsim_internal INTERFACE)
target_include_directories(wearsim_internal INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/engine/src>)
target_link_libraries(wearsim_internal INTERFACE wearsim_kernels Eigen3::Eigen)
target_link_libraries(wearsim
  PRIVATE wearsim_kernels tomlplusplus::tomlplusplus TBB::tbb ${WEARSIM_FFTW3_LIBRARY}
          $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_include_directories(wearsim PRIVATE ${WEARSIM_FFTW3_INCLUDE_DIR})
# The engine's sources include each other root-qualified (#include "step/stepper.hpp"),
# relative to engine/src.
target_include_directories(wearsim PRIVATE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/engine/src>)
target_compile_definitions(wearsim PRIVATE WEARSIM_VERSION="${PROJECT_VERSION}")
target_compile_options(wearsim PRIVATE -Wall -Wextra -Wpedantic)
# Value-safe flags that let the contact and wear loops vectorise (kernels/batch.hpp): sqrt
# need not set errno, a speculated division need not trap. -ffp-contract=off forbids fused
# multiply-adds, so results are bit-identical for every WEARSIM_ARCH. WEARSIM_CODEGEN_FLAGS
# also goes to the tests and benchmarks that compile the kernels themselves (test_kernels,
# bench_kernels), so that they test and time the library's code.
set(WEARSIM_CODEGEN_FLAGS -fno-math-errno -fno-trapping-math -ffp-contract=off)
if(WEARSIM_ARCH)  # "", OFF, NO, FALSE, 0: the compiler's default instruction set
  include(CheckCXXCompilerFlag)
  string(MAKE_C_IDENTIFIER "WEARSIM_MARCH_${WEARSIM_ARCH}_OK" arch_check)
  check_cxx_compiler_flag("-march=${WEARSIM_ARCH}" ${arch_check})
  if(NOT ${arch_check})
    message(FATAL_ERROR "WEARSIM_ARCH=${WEARSIM_ARCH}: ${CMAKE_CXX_COMPILER} does not accept "
      "-march=${WEARSIM_ARCH}; use native, x86-64-v2, x86-64-v3, x86-64-v4, or OFF")
  endif()
  list(APPEND WEARSIM_CODEGEN_FLAGS "-march=${WEARSIM_ARCH}")
  message(STATUS "wearsim: instruction set -march=${WEARSIM_ARCH}")
else()
  message(STATUS "wearsim: instruction set: the compiler's default (WEARSIM_ARCH=\"${WEARSIM_ARCH}\")")
endif()
target_compile_options(wearsim PRIVATE ${WEARSIM_CODEGEN_FLAGS})
set_target_properties(wearsim PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME wearsim)

# ---- install: library, the API headers (engine/include/wearsim: wearsim.hpp includes them
# all), CMake package config (find_package(wearsim CONFIG)). The kernels and engine/src are
# internal and not installed; wearsim_kernels is exported only as the static library's
# link-only dependency (it has no headers in the install tree).
install(TARGETS wearsim wearsim_kernels EXPORT wearsimTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY engine/include/wearsim
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT wearsimTargets NAMESPACE wearsim::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wearsim)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/wearsimConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/wearsimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wearsim)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wearsimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wearsimConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/wearsimConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wearsim)

if(WEARSIM_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(WEARSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WEARSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(WEARSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
