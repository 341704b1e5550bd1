# platform/linux: the real drivers (UDP, SocketCAN, libgpiod, V4L2 camera, pose over UDP).
# Target platform_linux, namespace plat. No simulator is linked here: flight builds use it.
add_library(platform_linux STATIC
  clock.cpp
  udp_socket.cpp
  can_signal.cpp
  quadfsw_can.cpp
  can_channel.cpp
  can_bus.cpp
  gpio.cpp
  motor_switch.cpp
  pose_udp.cpp
  camera.cpp
  camera_udp.cpp
  bench_can.cpp
  thread_acct.cpp
  cpu_affinity.cpp)
target_include_directories(platform_linux PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(platform_linux PUBLIC fsw_devices Threads::Threads PRIVATE PkgConfig::GPIOD ${OpenCV_LIBS})

# Drivers table + the run modes of build/bin/fsw that use the real drivers (--hil, --flight).
if(TARGET fsw_core)
  add_library(platform_linux_exec STATIC exec/driver_set.cpp exec/driver_health.cpp exec/preflight.cpp
    exec/preflight_probe.cpp)
  target_include_directories(platform_linux_exec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/exec)
  target_link_libraries(platform_linux_exec PUBLIC platform_linux fsw_core)
endif()
if(TARGET fsw AND TARGET platform_linux_exec)
  target_sources(fsw PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/exec/run_modes.cpp)
  target_link_libraries(fsw PRIVATE platform_linux_exec)
  if(FSW_FLIGHT)
    target_compile_definitions(fsw PRIVATE FSW_FLIGHT_BUILD=1)
  endif()
endif()

# The bench simulator's side of the HIL links (world adapter + real-time runner).
add_library(platform_linux_bench STATIC bench/bench_runner.cpp bench/stall_monitor.cpp)
target_include_directories(platform_linux_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bench)
target_link_libraries(platform_linux_bench PUBLIC platform_linux)

# build/bin/bench_sim: needs the simulated world and the SIL report code (never in flight).
# sil_runner is defined after this folder (root visits platform/sim/sil later); a target named
# in target_link_libraries may be defined later, so test for its sources instead.
if(TARGET sim_world AND TARGET platform_linux_exec AND NOT FSW_FLIGHT
   AND EXISTS ${CMAKE_SOURCE_DIR}/platform/sim/sil/sil_report.hpp)
  # The bench's ground: operator commands out, telemetry in, per-packet edges for the report.
  add_library(platform_linux_hil STATIC bench/hil_ground.cpp bench/hil_telemetry.cpp)
  target_include_directories(platform_linux_hil PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/bench)
  target_link_libraries(platform_linux_hil PUBLIC platform_linux autonomy_app)
  add_executable(bench_sim bench/bench_sim_main.cpp bench/sim_bench_world.cpp)
  target_include_directories(bench_sim PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(bench_sim PRIVATE platform_linux_hil platform_linux_bench platform_linux_exec sim_world
    sil_runner sil_tables autonomy_app CLI11::CLI11)
endif()
