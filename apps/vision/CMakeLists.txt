# Vision: pure logic library (no bus), tools, benchmark; the app shell is added once the
# framework API exists (see docs/vision.md).
set(_vision_logic_src
  features.cpp
  matcher.cpp
  homography.cpp)
foreach(_f geometry.cpp ingress.cpp pipeline.cpp refine.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_f})
    list(APPEND _vision_logic_src ${_f})
  endif()
endforeach()
add_library(vision_logic STATIC ${_vision_logic_src})
target_include_directories(vision_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vision_logic PUBLIC Eigen3::Eigen ${OpenCV_LIBS} PkgConfig::TOMLPP PRIVATE fsw_simd)
target_include_directories(vision_logic SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# App shell (needs the framework): table schema + worker task + bus wiring.
if(TARGET fsw_core AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vision_app.cpp)
  add_library(vision_app STATIC vision_app.cpp vision_table.cpp)
  target_link_libraries(vision_app PUBLIC vision_logic camera_logic fsw_core)
endif()

# Test/evaluation renderer of textured planes (not flight code).
add_library(vision_synth STATIC tools/synth_scene.cpp tools/eval_core.cpp)
target_include_directories(vision_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools)
target_link_libraries(vision_synth PUBLIC vision_logic)

# Real-image pair homography (vision_tool, photograph tests; not flight code).
add_library(vision_pair STATIC tools/image_pair.cpp)
target_include_directories(vision_pair PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools)
target_link_libraries(vision_pair PUBLIC vision_logic)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/vision_tool.cpp)
  add_executable(vision_tool tools/vision_tool.cpp)
  target_link_libraries(vision_tool PRIVATE vision_pair vision_logic CLI11::CLI11)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/vision_eval.cpp AND TARGET vision_app)
  add_executable(vision_eval tools/vision_eval.cpp tools/flight_params.cpp)
  target_link_libraries(vision_eval PRIVATE vision_synth vision_logic vision_app CLI11::CLI11 PkgConfig::TOMLPP)
  if(TARGET sim_world)
    target_link_libraries(vision_eval PRIVATE sim_world)
    target_compile_definitions(vision_eval PRIVATE VISION_HAVE_SIM=1)
  endif()
endif()
# Ingress accuracy on the simulated world (needs sim::Renderer).
if(TARGET sim_world AND TARGET vision_app AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/ingress_eval.cpp)
  add_executable(ingress_eval tools/ingress_eval.cpp tools/flight_params.cpp)
  target_link_libraries(ingress_eval PRIVATE vision_synth vision_logic vision_app sim_world CLI11::CLI11 PkgConfig::TOMLPP)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/vision_bench.cpp)
  fsw_add_benchmark(NAME vision_bench JSON vision.json SOURCES bench/vision_bench.cpp LIBS vision_synth vision_logic fsw_bench_main)
endif()

