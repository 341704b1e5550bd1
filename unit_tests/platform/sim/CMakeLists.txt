# Suites for the simulated world (platform/sim). Each runs in seconds.
fsw_add_cpputest(NAME sim_scenario_tests SOURCES test_scenario.cpp LIBS sim_world TIMEOUT 60)
fsw_add_cpputest(NAME sim_renderer_tests SOURCES test_renderer.cpp LIBS sim_world TIMEOUT 120)
