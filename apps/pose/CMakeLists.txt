# pose: vehicle state from the external pose source (pure logic + app shell).
add_library(pose_logic STATIC pose_monitor.cpp onboard_pose.cpp)
target_link_libraries(pose_logic PUBLIC fsw_msgs estimation)
target_include_directories(pose_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
target_link_libraries(pose_logic PUBLIC fsw_devices)

if(TARGET fsw_core)
  add_library(pose_app STATIC pose_app.cpp pose_table.cpp)
  target_link_libraries(pose_app PUBLIC pose_logic fsw_core)
endif()
