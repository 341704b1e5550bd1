# Suites for the simulated world (platform/sim). Each runs in seconds.
fsw_add_cpputest(NAME sim_scenario_tests SOURCES test_scenario.cpp LIBS sim_world TIMEOUT 60)
# docs/scenarios.md's key tables are generated from the schema: fails when the doc drifts.
add_test(NAME sim_scenario_doc_check COMMAND scenario_doc --check ${CMAKE_SOURCE_DIR}/docs/scenarios.md)
fsw_test_timeout(sim_scenario_doc_check 30)
fsw_add_cpputest(NAME sim_renderer_tests SOURCES test_renderer.cpp LIBS sim_world TIMEOUT 120)
# Software-in-the-loop integration suite (landing engineer).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sil/CMakeLists.txt)
  add_subdirectory(sil)
endif()
fsw_add_cpputest(NAME sim_world_tests SOURCES test_world.cpp LIBS sim_world TIMEOUT 120)
fsw_add_cpputest(NAME sim_fault_tests SOURCES test_faults.cpp LIBS sim_world TIMEOUT 60)
add_subdirectory(campaign)
if(TARGET campaign)
  # Campaign shards (--shard I/N) merged (campaign merge) give the whole campaign's summary.
  add_test(NAME sim_campaign_shard_merge
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign_shard_merge.sh $<TARGET_FILE:campaign>
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(sim_campaign_shard_merge PROPERTIES LABELS sil)
  fsw_test_timeout(sim_campaign_shard_merge 300)
  # The same for the envelope variant: its draws and bins survive the shards and the merge.
  add_test(NAME sim_campaign_envelope_shard_merge
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign_shard_merge.sh $<TARGET_FILE:campaign> --variant envelope
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(sim_campaign_envelope_shard_merge PROPERTIES LABELS sil)
  fsw_test_timeout(sim_campaign_envelope_shard_merge 300)
endif()
if(TARGET campaign)
  # docs/autonomy.md's table of envelope ranges is the campaign's own: fails when they drift.
  add_test(NAME sim_envelope_ranges_doc_check
           COMMAND bash -c "diff <(\"$0\" --print-envelope-ranges) <(sed -n '/<!-- envelope-ranges -->/,/<!-- end envelope-ranges -->/p' docs/autonomy.md | sed '1d;$d')"
                   $<TARGET_FILE:campaign>
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  fsw_test_timeout(sim_envelope_ranges_doc_check 30)
endif()
if(TARGET fsw AND TARGET gnd)
  # A SIL recording is the ground tool's .tlm format (lib/tlm_record): gnd replay reads it whole.
  add_test(NAME sim_sil_record_replay
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sil_record_replay.sh $<TARGET_FILE:fsw> $<TARGET_FILE:gnd>
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(sim_sil_record_replay PROPERTIES LABELS sil)
  fsw_test_timeout(sim_sil_record_replay 120)
endif()
fsw_add_cpputest(NAME sim_range_baro_tests SOURCES test_range_baro.cpp LIBS sim_world TIMEOUT 60)
