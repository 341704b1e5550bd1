if(TARGET run_scoring)
  fsw_add_cpputest(NAME sil_run_scoring_tests SOURCES test_run_scoring.cpp LIBS run_scoring TIMEOUT 30)
endif()
if(TARGET sil_runner)
  fsw_add_cpputest(NAME sil_landing_tests SOURCES test_sil.cpp LIBS sil_runner TIMEOUT 300 LABELS sil)
  fsw_add_cpputest(NAME sil_onboard_tests SOURCES test_sil_onboard.cpp LIBS sil_runner TIMEOUT 300 LABELS sil)
  fsw_add_cpputest(NAME sil_touchdown_sim_tests SOURCES test_touchdown_sim.cpp
    LIBS sim_world control_logic touchdown_logic TIMEOUT 60 LABELS sil)
endif()
