# autonomy: mission core, landing and ingress missions, estimators (pure logic) + app shell.
add_library(autonomy_logic STATIC refinement.cpp estimators.cpp candidates.cpp mission.cpp mission_core.cpp landing_mission.cpp ingress_mission.cpp)
target_link_libraries(autonomy_logic PUBLIC fsw_msgs)
target_include_directories(autonomy_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
target_link_libraries(autonomy_logic PUBLIC fsw_devices)
# The camera calibration's declaration (header only here: the field-of-view defaults).
target_include_directories(autonomy_logic PUBLIC ${CMAKE_SOURCE_DIR}/lib/camera_model)

if(TARGET fsw_core)
  add_library(autonomy_app STATIC autonomy_app.cpp autonomy_table.cpp vision_input.cpp vision_activity.cpp)
  target_link_libraries(autonomy_app PUBLIC autonomy_logic camera_model fsw_core)
endif()
