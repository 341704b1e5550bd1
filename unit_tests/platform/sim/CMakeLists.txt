# Suites for the simulated world (platform/sim). Each runs in seconds.
fsw_add_cpputest(NAME sim_scenario_tests SOURCES test_scenario.cpp LIBS sim_world TIMEOUT 60)
fsw_add_cpputest(NAME sim_renderer_tests SOURCES test_renderer.cpp LIBS sim_world TIMEOUT 120)
# Software-in-the-loop integration suite (landing engineer).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sil/CMakeLists.txt)
  add_subdirectory(sil)
endif()
fsw_add_cpputest(NAME sim_world_tests SOURCES test_world.cpp LIBS sim_world TIMEOUT 120)
