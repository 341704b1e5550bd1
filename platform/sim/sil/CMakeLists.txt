# Software-in-the-loop glue (landing engineer): the whole flight software with the simulated
# world in lockstep. Part of the build only with the simulator (FSW_FLIGHT=OFF).
if(TARGET sim_world AND TARGET fsw_core AND TARGET fsw AND EXISTS ${CMAKE_SOURCE_DIR}/platform/sim/world.cpp)
  # Scenario overrides of the flight tables: shared with the HIL bench (bench_sim).
  add_library(sil_tables STATIC sil_tables.cpp)
  target_include_directories(sil_tables PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(sil_tables PUBLIC sim_world table_text)
  # The one scoring of a run (SIL, campaigns, HIL bench) and the report it fills.
  add_library(run_scoring STATIC run_scoring.cpp sil_report.cpp)
  target_include_directories(run_scoring PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
  target_link_libraries(run_scoring PUBLIC sim_world)
  add_library(sil_runner STATIC sil_runner.cpp telemetry_recorder.cpp)
  target_include_directories(sil_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
  target_link_libraries(sil_runner PUBLIC run_scoring sil_tables tlm_record sim_world fsw_core app_registry autonomy_app PkgConfig::SODIUM)
  # The SIL run mode registers itself with the flight executable (fsw/exec/run_mode.hpp).
  target_sources(fsw PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/sil_run_mode.cpp)
  target_link_libraries(fsw PRIVATE sil_runner)
  target_compile_definitions(fsw PRIVATE FSW_WITH_SIL=1)
endif()
