# Vision: pure logic library (no bus) and the app shell. Evaluation tools are in tools/vision,
# the benchmark in bench/vision (see docs/vision.md).
set(_vision_logic_src
  features.cpp
  matcher.cpp
  homography.cpp
  refine.cpp
  plane_motion.cpp
  plane_alignment.cpp
  camera_geometry.cpp
  footprint.cpp
  opening_detector.cpp
  vision_result.cpp
  tracking.cpp
  plane_fit.cpp
  landing_solver.cpp
  ingress_solver.cpp
  diagnostics.cpp
  pipeline.cpp)
add_library(vision_logic STATIC ${_vision_logic_src})
target_link_libraries(vision_logic PUBLIC fsw_msgs)
# The camera calibration's declaration (header only here: CameraModel's defaults).
target_include_directories(vision_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/fsw/include
                           ${PROJECT_SOURCE_DIR}/lib/camera_model)
target_link_libraries(vision_logic PUBLIC Eigen3::Eigen ${OpenCV_LIBS} PkgConfig::TOMLPP PRIVATE fsw_simd)
target_include_directories(vision_logic SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# App shell (needs the framework): table schema + worker task + bus wiring.
if(TARGET fsw_core AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vision_app.cpp)
  add_library(vision_app STATIC vision_app.cpp vision_table.cpp)
  target_link_libraries(vision_app PUBLIC vision_logic camera_model fsw_core)
endif()
