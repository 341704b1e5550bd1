if(TARGET run_scoring)
  fsw_add_cpputest(NAME sil_run_scoring_tests SOURCES test_run_scoring.cpp LIBS run_scoring TIMEOUT 30)
endif()
if(TARGET sil_runner)
  fsw_add_cpputest(NAME sil_landing_tests SOURCES test_sil.cpp LIBS sil_runner TIMEOUT 300 LABELS sil)
  fsw_add_cpputest(NAME sil_onboard_tests SOURCES test_sil_onboard.cpp LIBS sil_runner TIMEOUT 300 LABELS sil)
  fsw_add_cpputest(NAME sil_touchdown_sim_tests SOURCES test_touchdown_sim.cpp
    LIBS sim_world control_logic touchdown_logic TIMEOUT 60 LABELS sil)
endif()
if(TARGET sil_tables)
  # The flight camera table SIL writes: true camera plus the scenario's [flight_camera] errors.
  fsw_add_cpputest(NAME sil_tables_tests SOURCES test_sil_tables.cpp LIBS sil_tables camera_model TIMEOUT 30)
endif()
