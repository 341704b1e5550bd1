# The camera calibration (tables/camera.toml schema and its typed view) and the frame-rate
# rule: used by the camera, vision and autonomy apps.
add_library(camera_model STATIC camera_calibration.cpp rate_gate.cpp)
target_include_directories(camera_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(camera_model PUBLIC fsw_core)
