cmake_minimum_required(VERSION 3.22)
project(quadfsw VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(FSW_BENCH_DIR ${CMAKE_BINARY_DIR}/bench)
set(FSW_SOURCE_ROOT ${CMAKE_SOURCE_DIR})

option(FSW_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# make flight: the aircraft configuration. The simulator (platform/sim) and the test suites are
# left out so nothing simulated can be linked into the flight executable.
option(FSW_FLIGHT "Flight configuration: real drivers only, no simulator" OFF)
set(FSW_SANITIZE "" CACHE STRING "Comma-separated sanitizers, e.g. address,undefined")
set(FSW_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzzer runs under make fuzz")

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# No fused multiply-add anywhere: aarch64 has FMA in its baseline and GCC fuses a*b+c into it by
# default (in C++ even with -std=c++17), which rounds once instead of twice and makes the board
# build fly a different trajectory from the x86-64 build. The x86-64 baseline and the AVX2
# clones (fsw/simd_dispatch.hpp) have no FMA, so there the flag changes no instruction.
add_compile_options(-ffp-contract=off)
if(FSW_SANITIZE)
  add_compile_options(-fsanitize=${FSW_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${FSW_SANITIZE})
  add_compile_definitions(FSW_SANITIZED=1)
endif()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d video videoio)
find_package(benchmark REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
pkg_check_modules(CPPUTEST REQUIRED IMPORTED_TARGET cpputest)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod)

include(cmake/fsw_helpers.cmake)
include(CTest)

# Each component owns its CMakeLists.txt; the root only visits them in dependency order.
set(FSW_COMPONENT_DIRS
  fsw
  msg
  lib
  platform/sim
  platform/linux
  apps
  tools
  bench
  platform/sim/sil
  platform/sim/campaign
  ground)
if(CMAKE_CROSSCOMPILING)
  # A cross-build is for the board; the ground tool (and its HTTP console) runs on the ground
  # machine and is built natively there.
  list(REMOVE_ITEM FSW_COMPONENT_DIRS ground)
endif()
if(FSW_FLIGHT)
  list(REMOVE_ITEM FSW_COMPONENT_DIRS platform/sim platform/sim/sil platform/sim/campaign)
  # Every library sees it, so flight-only refusals (e.g. ci's bench/sim modes) are compiled in.
  add_compile_definitions(FSW_FLIGHT_BUILD=1)
endif()
foreach(dir ${FSW_COMPONENT_DIRS})
  if(EXISTS ${CMAKE_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(NOT FSW_FLIGHT)
  add_subdirectory(unit_tests)
endif()

add_custom_target(run_benchmarks)
get_property(_benches GLOBAL PROPERTY FSW_BENCHMARKS)
foreach(entry ${_benches})
  string(REPLACE "|" ";" parts ${entry})
  list(GET parts 0 bench_target)
  list(GET parts 1 bench_json)
  add_custom_target(run_${bench_target}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${FSW_BENCH_DIR}
    COMMAND $<TARGET_FILE:${bench_target}> --benchmark_out=${FSW_BENCH_DIR}/${bench_json} --benchmark_out_format=json
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    DEPENDS ${bench_target} USES_TERMINAL)
  add_dependencies(run_benchmarks run_${bench_target})
endforeach()

if(FSW_FUZZ)
  add_custom_target(fuzz_targets)
  add_custom_target(run_fuzz)
  get_property(_fuzzers GLOBAL PROPERTY FSW_FUZZERS)
  foreach(fz ${_fuzzers})
    add_dependencies(fuzz_targets ${fz})
    get_property(_seeds GLOBAL PROPERTY FSW_FUZZ_CORPUS_${fz})
    add_custom_target(run_${fz}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/corpus/${fz}
      COMMAND $<TARGET_FILE:${fz}> -max_total_time=${FSW_FUZZ_SECONDS} -print_final_stats=1
              ${CMAKE_BINARY_DIR}/corpus/${fz} ${_seeds}
      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
      DEPENDS ${fz} USES_TERMINAL)
    add_dependencies(run_fuzz run_${fz})
  endforeach()
endif()
