# Registry of every app (one line per app in app_registry.cpp + its target here).
add_library(app_registry STATIC app_registry.cpp)
target_include_directories(app_registry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(app_registry PUBLIC fsw_core
  heartbeat_app
  pose_app autonomy_app control_app touchdown_app
  ci_app to_app
  logger_app
  camera_app vision_app
  platform_linux_exec)
