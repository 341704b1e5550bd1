# control: outer-loop position PID (pure logic + app shell).
add_library(control_logic STATIC position_controller.cpp blind_descent.cpp)
target_link_libraries(control_logic PUBLIC fsw_msgs)
target_include_directories(control_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
target_link_libraries(control_logic PUBLIC fsw_devices)

if(TARGET fsw_core)
  add_library(control_app STATIC control_app.cpp control_table.cpp)
  target_link_libraries(control_app PUBLIC control_logic fsw_core)
endif()
