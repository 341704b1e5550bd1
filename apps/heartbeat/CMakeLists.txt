add_library(heartbeat_logic STATIC heartbeat_logic.cpp heartbeat_table.cpp)
target_link_libraries(heartbeat_logic PUBLIC fsw_msgs)
target_include_directories(heartbeat_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(heartbeat_logic PUBLIC fsw_core)

add_library(heartbeat_app STATIC heartbeat_app.cpp)
target_link_libraries(heartbeat_app PUBLIC heartbeat_logic fsw_core)
