add_library(camera_logic STATIC camera_logic.cpp)
target_link_libraries(camera_logic PUBLIC fsw_msgs)
target_include_directories(camera_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(camera_logic PUBLIC fsw_core camera_model)

add_library(camera_app STATIC camera_app.cpp)
target_link_libraries(camera_app PUBLIC camera_logic fsw_core)
