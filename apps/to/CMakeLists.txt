# apps/to: telemetry output. to_logic is pure (routing with per-id rate limits, image
# segmentation and the ground's reassembly); to_app wires it to the bus and UDP.
add_library(to_logic STATIC
  to_router.cpp
  to_image.cpp)
target_link_libraries(to_logic PUBLIC fsw_msgs)
target_include_directories(to_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET fsw_core)
  target_link_libraries(to_logic PUBLIC fsw_core)
else()
  target_link_libraries(to_logic PUBLIC fsw_devices)
endif()
target_link_libraries(to_logic PUBLIC opencv_core opencv_imgcodecs)

if(TARGET fsw_core AND TARGET platform_linux)
  add_library(to_app STATIC to_app.cpp to_table.cpp)
  target_link_libraries(to_app PUBLIC to_logic fsw_core)
endif()
