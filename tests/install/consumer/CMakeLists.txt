# A separate project that uses an installed wearsim, as an embedding application would.
cmake_minimum_required(VERSION 3.22)
project(wearsim_consumer LANGUAGES CXX)

find_package(wearsim 0.1 CONFIG REQUIRED)
message(STATUS "wearsim ${wearsim_VERSION} from ${wearsim_DIR}")

# The test passes the prefix it installed into: make sure that copy is the one found.
if(WEARSIM_EXPECTED_PREFIX)
  file(REAL_PATH "${WEARSIM_EXPECTED_PREFIX}" expected)
  file(REAL_PATH "${wearsim_DIR}" found)
  string(FIND "${found}/" "${expected}/" pos)
  if(NOT pos EQUAL 0)
    message(FATAL_ERROR "found wearsim in ${found}, not under ${expected}")
  endif()
endif()

add_executable(wearsim_consumer main.cpp)
target_link_libraries(wearsim_consumer PRIVATE wearsim::wearsim)
target_compile_features(wearsim_consumer PRIVATE cxx_std_20)
