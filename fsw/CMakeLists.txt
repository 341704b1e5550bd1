# Framework core. Targets:
#   fsw_devices      INTERFACE: device interfaces only (fsw/devices.hpp)
#   fsw_core         the framework library every app links
#   fsw_alloc_probe  heap-allocation counter for tests and benchmarks
#   fsw              the flight executable (build/bin/fsw)
#   fsw_dict         writes the message dictionary (JSON), docs/icd.md and docs/tables.md
#   fsw_bench        Google Benchmark suite (build/bench/fsw.json)
add_library(fsw_devices INTERFACE)
target_include_directories(fsw_devices INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
# fsw/simd_dispatch.hpp alone: how the vision and renderer hot kernels are dispatched per target.
add_library(fsw_simd INTERFACE)
target_include_directories(fsw_simd INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_library(fsw_core STATIC
  src/msg.cpp
  src/sb.cpp
  src/clock.cpp
  src/event.cpp
  src/table.cpp
  src/params.cpp
  src/standard_app.cpp
  src/frame_pool.cpp
  src/worker.cpp
  src/app.cpp
  src/devices.cpp
  src/command_ref.cpp
  src/scheduler.cpp
  src/executive.cpp)
target_include_directories(fsw_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fsw_core PUBLIC fsw_devices Threads::Threads PRIVATE PkgConfig::TOMLPP)

add_library(fsw_alloc_probe STATIC testsupport/alloc_probe.cpp)
target_include_directories(fsw_alloc_probe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testsupport)

# The flight executable. Another component adds a run mode (e.g. --scenario) by adding a
# source file that registers a fsw::exec::RunMode: target_sources(fsw PRIVATE <file>) and
# target_link_libraries(fsw PRIVATE <its lib>) from its own CMakeLists.txt (see
# fsw/exec/run_mode.hpp).
add_executable(fsw exec/main.cpp exec/run_mode.cpp)
target_include_directories(fsw PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/exec)
target_link_libraries(fsw PRIVATE fsw_core app_registry CLI11::CLI11)
if(FSW_FLIGHT)
  set(_fsw_configuration flight)
else()
  set(_fsw_configuration full)
endif()
target_compile_definitions(fsw PRIVATE FSW_VERSION="${PROJECT_VERSION}"
  FSW_TARGET_PROCESSOR="${CMAKE_SYSTEM_PROCESSOR}" FSW_CONFIGURATION="${_fsw_configuration}")

add_executable(fsw_dict exec/dict_main.cpp)
target_link_libraries(fsw_dict PRIVATE fsw_core app_registry CLI11::CLI11)

add_library(fsw_bench_main STATIC bench/bench_main.cpp)
target_include_directories(fsw_bench_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bench)
target_link_libraries(fsw_bench_main PUBLIC benchmark::benchmark)
fsw_add_benchmark(NAME fsw_bench JSON fsw.json
  SOURCES bench/fsw_bench.cpp
  LIBS fsw_core fsw_alloc_probe fsw_bench_main Threads::Threads)

# Fuzzers of every parser a corrupt file or a hostile link reaches (make fuzz with clang;
# corpus replay in make test otherwise). ci_ingest_fuzzer lives in apps/ci.
fsw_add_fuzzer(NAME fsw_table_fuzzer SOURCES fuzz/fuzz_table.cpp LIBS fsw_core)
fsw_add_fuzzer(NAME fsw_dispatch_fuzzer SOURCES fuzz/fuzz_dispatch.cpp LIBS fsw_core)
fsw_add_fuzzer(NAME fsw_exec_dispatch_fuzzer SOURCES fuzz/fuzz_exec_dispatch.cpp LIBS fsw_core)
fsw_add_fuzzer(NAME pose_udp_fuzzer SOURCES fuzz/fuzz_pose_udp.cpp LIBS platform_linux)
fsw_add_fuzzer(NAME can_fuzzer SOURCES fuzz/fuzz_can.cpp LIBS platform_linux)
fsw_add_fuzzer(NAME camera_udp_fuzzer SOURCES fuzz/fuzz_camera_udp.cpp LIBS platform_linux)
fsw_add_fuzzer(NAME gnd_tlm_fuzzer
  SOURCES fuzz/fuzz_gnd_tlm.cpp ${CMAKE_SOURCE_DIR}/ground/gnd_codec.cpp ${CMAKE_SOURCE_DIR}/lib/tlm_record/tlm_record.cpp
  LIBS ci_app to_app
  INCLUDES ${CMAKE_SOURCE_DIR}/ground ${CMAKE_SOURCE_DIR}/lib/tlm_record)
# The bench's reader of fsw's telemetry (the bench link, fsw -> bench).
fsw_add_fuzzer(NAME hil_telemetry_fuzzer
  SOURCES fuzz/fuzz_hil_telemetry.cpp ${CMAKE_SOURCE_DIR}/platform/linux/bench/hil_telemetry.cpp
  LIBS platform_linux autonomy_app
  INCLUDES ${CMAKE_SOURCE_DIR}/platform/linux/bench ${CMAKE_SOURCE_DIR})
if(NOT FSW_FLIGHT)
  fsw_add_fuzzer(NAME scenario_fuzzer
    SOURCES fuzz/fuzz_scenario.cpp ${CMAKE_SOURCE_DIR}/platform/sim/scenario.cpp
            ${CMAKE_SOURCE_DIR}/platform/sim/scenario_load.cpp ${CMAKE_SOURCE_DIR}/platform/sim/scenario_schema.cpp
            ${CMAKE_SOURCE_DIR}/platform/sim/faults.cpp
    LIBS fsw_core PkgConfig::TOMLPP autonomy_logic
    INCLUDES ${CMAKE_SOURCE_DIR}/platform/sim ${CMAKE_SOURCE_DIR})
endif()
