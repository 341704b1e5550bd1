if(TARGET sil_runner)
  fsw_add_cpputest(NAME sil_landing_tests SOURCES test_sil.cpp LIBS sil_runner TIMEOUT 120 LABELS sil)
endif()
