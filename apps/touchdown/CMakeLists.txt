# touchdown: accelerometer touchdown detector and motor cut (pure logic + app shell).
add_library(touchdown_logic STATIC touchdown_detector.cpp)
target_include_directories(touchdown_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
target_link_libraries(touchdown_logic PUBLIC fsw_devices)
