# apps/logger: on-board recording of telemetry and camera frames with bounded disk use.
# logger_logic is pure (file ring, record policy); logger_app is the bus shell.
add_library(logger_logic STATIC log_store.cpp record_policy.cpp)
target_link_libraries(logger_logic PUBLIC fsw_msgs)
target_include_directories(logger_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(logger_logic PUBLIC fsw_devices)

if(TARGET fsw_core)
  add_library(logger_app STATIC logger_app.cpp logger_table.cpp)
  target_link_libraries(logger_app PUBLIC logger_logic fsw_core)
endif()
