cmake_minimum_required(VERSION 3.25)
project(saflip VERSION 0.1.0 LANGUAGES CXX)

# Options a preset sets; defaults suit a developer's first build.
option(SAFLIP_WERROR "Treat warnings as errors (CI)" OFF)
option(SAFLIP_BUILD_TESTS "Build unit, golden and property tests" ON)
option(SAFLIP_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(SAFLIP_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(SAFLIP_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# The cross builds (`nuc`, `aarch64` presets) build what flies and nothing else: the flight code
# (core, hal, drivers, rt_loop) and its unit, golden and property tests. Host tools (sim, calib),
# benchmarks, fuzzers, HIL and lint stay with the native builds.
option(SAFLIP_FLIGHT_ONLY "Build only the flight code and its tests (cross builds)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SaflipModule)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

if(SAFLIP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

# One-way dependencies (DESIGN 2): core <- hal <- drivers <- rt_loop; sim and calib are host tools;
# deploy packages saflip-fw and so comes last.
set(saflip_top_dirs core hal drivers rt_loop calib sim tests bench deploy)
if(SAFLIP_FLIGHT_ONLY)
  list(REMOVE_ITEM saflip_top_dirs calib sim bench)
endif()
foreach(dir ${saflip_top_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    if((dir STREQUAL "tests" AND NOT SAFLIP_BUILD_TESTS) OR (dir STREQUAL "bench" AND NOT SAFLIP_BUILD_BENCH))
      continue()
    endif()
    add_subdirectory(${dir})
  endif()
endforeach()
