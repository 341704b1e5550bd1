if(TARGET campaign_envelope)
  # The envelope campaign's draws: inside the documented ranges, fair, one group per slice.
  fsw_add_cpputest(NAME sim_envelope_draw_tests SOURCES test_envelope_campaign.cpp LIBS campaign_envelope TIMEOUT 120)
endif()
