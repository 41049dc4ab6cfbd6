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
option(WEARSIM_NATIVE "Tune for this machine's instruction set (-march=native)" ON)

# All from Debian 12 packages (tools/install_deps.sh installs them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TBB REQUIRED)

include(GNUInstallDirs)

# ---- kernels: header-only pure functions (no I/O, no state) -------------------------------
add_library(wearsim_kernels INTERFACE)
target_include_directories(wearsim_kernels INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/kernels/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(wearsim_kernels INTERFACE cxx_std_20)

# ---- the library: engine (data layout, protocols, scene files, output) + kernels ----------
add_library(wearsim STATIC
  engine/src/scene.cpp
  engine/src/material.cpp
  engine/src/surface.cpp
  engine/src/neighbour_list.cpp
  engine/src/impact.cpp
  engine/src/scene_file.cpp
  engine/src/output.cpp
  engine/src/sweep.cpp
  engine/src/converge.cpp
  engine/src/scratch.cpp
  engine/src/scratch_output.cpp
  engine/src/state.cpp)
add_library(wearsim::wearsim ALIAS wearsim)
target_include_directories(wearsim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/engine/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(wearsim
  PUBLIC wearsim_kernels
  PRIVATE tomlplusplus::tomlplusplus TBB::tbb
          $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_definitions(wearsim PRIVATE WEARSIM_VERSION="${PROJECT_VERSION}")
target_compile_options(wearsim PRIVATE -Wall -Wextra -Wpedantic)
# Value-safe flags that let the contact and wear loops vectorise (kernels/batch.hpp): sqrt
# need not set errno, a speculated division need not trap. -ffp-contract=off forbids fused
# multiply-adds, so results are bit-identical with and without WEARSIM_NATIVE.
target_compile_options(wearsim PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)
if(WEARSIM_NATIVE)
  target_compile_options(wearsim PRIVATE -march=native)
endif()
set_target_properties(wearsim PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME wearsim)

# ---- install: library, headers, CMake package config (find_package(wearsim CONFIG)) -------
install(TARGETS wearsim wearsim_kernels EXPORT wearsimTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY engine/include/wearsim kernels/include/wearsim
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
