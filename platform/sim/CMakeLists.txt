# The simulated world: scenario, vehicle, contact, sensors, camera renderer. No bus inside.
add_library(sim_world STATIC
  scenario.cpp
  scenario_load.cpp
  scenario_schema.cpp
  camera_model.cpp
  texture.cpp
  renderer.cpp
  renderer_planes.cpp
  vehicle.cpp
  contact.cpp
  world.cpp
  faults.cpp
  sim_devices.cpp)
target_include_directories(sim_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# autonomy_logic: the autonomy phase names a [[faults]] trigger may give (one source).
target_link_libraries(sim_world PUBLIC fsw_core fsw_devices Eigen3::Eigen ${OpenCV_LIBS} PRIVATE PkgConfig::TOMLPP fsw_simd autonomy_logic)
target_include_directories(sim_world SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

add_executable(sim_render tools/sim_render.cpp)
# docs/scenarios.md's key tables from the scenario schema (checked by sim_scenario_doc_check).
add_executable(scenario_doc tools/scenario_doc.cpp)
target_link_libraries(scenario_doc PRIVATE sim_world CLI11::CLI11)
target_link_libraries(sim_render PRIVATE sim_world CLI11::CLI11)

# The SIL speed benchmark needs the SIL runner, defined later (platform/sim/sil) and absent in
# some configurations: linked and compiled in only where the target exists.
fsw_add_benchmark(NAME sim_bench_render JSON sim.json SOURCES bench/bench_render.cpp bench/bench_sil.cpp
  LIBS sim_world fsw_bench_main $<TARGET_NAME_IF_EXISTS:sil_runner>)
target_compile_definitions(sim_bench_render PRIVATE $<$<TARGET_EXISTS:sil_runner>:SIM_BENCH_SIL=1>)
# The renderer's per-pixel loop needs no errno or FP-trap semantics; this lets floor/sqrt/
# conversions inline. (Not -ffast-math: results stay IEEE and repeatable.)
set_source_files_properties(renderer.cpp renderer_planes.cpp texture.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
