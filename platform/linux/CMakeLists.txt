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
  bench_can.cpp)
target_include_directories(platform_linux PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(platform_linux PUBLIC fsw_devices Threads::Threads PRIVATE PkgConfig::GPIOD ${OpenCV_LIBS})
