# touchdown: accelerometer touchdown detector and motor cut (pure logic + app shell).
add_library(touchdown_logic STATIC touchdown_detector.cpp pose_contact.cpp)
target_link_libraries(touchdown_logic PUBLIC fsw_msgs)
target_include_directories(touchdown_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
target_link_libraries(touchdown_logic PUBLIC fsw_devices)

if(TARGET fsw_core)
  add_library(touchdown_app STATIC touchdown_app.cpp touchdown_table.cpp)
  target_link_libraries(touchdown_app PUBLIC touchdown_logic fsw_core)
endif()
