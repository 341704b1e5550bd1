# Vision evaluation and test support (not flight code). Libraries: vision_synth (textured-plane
# ray caster and the evaluation core, for the unit tests, the benchmark and vision_eval) and
# vision_pair (real-image pair homography). Binaries: vision_tool, vision_eval, ingress_eval.
add_library(vision_synth STATIC synth_scene.cpp eval_core.cpp)
target_include_directories(vision_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vision_synth PUBLIC vision_logic)

# Real-image pair homography (vision_tool, photograph tests).
add_library(vision_pair STATIC image_pair.cpp)
target_include_directories(vision_pair PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vision_pair PUBLIC vision_logic)

add_executable(vision_tool vision_tool.cpp)
target_link_libraries(vision_tool PRIVATE vision_pair vision_logic CLI11::CLI11)

if(TARGET vision_app)
  add_executable(vision_eval vision_eval.cpp flight_params.cpp)
  target_link_libraries(vision_eval PRIVATE vision_synth vision_logic vision_app CLI11::CLI11 PkgConfig::TOMLPP)
  if(TARGET sim_world)
    target_link_libraries(vision_eval PRIVATE sim_world)
    target_compile_definitions(vision_eval PRIVATE VISION_HAVE_SIM=1)
  endif()
endif()
# Ingress accuracy on the simulated world (needs sim::Renderer).
if(TARGET sim_world AND TARGET vision_app)
  add_executable(ingress_eval ingress_eval.cpp flight_params.cpp)
  target_link_libraries(ingress_eval PRIVATE vision_synth vision_logic vision_app sim_world CLI11::CLI11 PkgConfig::TOMLPP)
endif()
