# Framework core suites (one executable per area keeps failures easy to locate).
fsw_add_cpputest(NAME fsw_msg_tests SOURCES test_msg.cpp test_byte_order.cpp LIBS fsw_core TIMEOUT 60)
fsw_add_cpputest(NAME fsw_sb_tests SOURCES test_sb.cpp LIBS fsw_core TIMEOUT 120)
fsw_add_cpputest(NAME fsw_alloc_tests SOURCES test_alloc.cpp LIBS fsw_core fsw_alloc_probe TIMEOUT 60)
fsw_add_cpputest(NAME fsw_event_tests SOURCES test_event.cpp LIBS fsw_core TIMEOUT 60)
fsw_add_cpputest(NAME fsw_table_tests SOURCES test_table.cpp LIBS fsw_core TIMEOUT 60)
fsw_add_cpputest(NAME fsw_sched_tests SOURCES test_scheduler.cpp LIBS fsw_core TIMEOUT 60)
fsw_add_cpputest(NAME fsw_worker_tests SOURCES test_worker.cpp LIBS fsw_core TIMEOUT 60)
fsw_add_cpputest(NAME fsw_frame_pool_tests SOURCES test_frame_pool.cpp LIBS fsw_core TIMEOUT 60)
fsw_add_cpputest(NAME fsw_exec_tests SOURCES test_executive.cpp LIBS fsw_core TIMEOUT 60)
fsw_add_cpputest(NAME fsw_command_ref_tests SOURCES test_command_ref.cpp LIBS fsw_core TIMEOUT 60)

# The flight executable itself: lockstep run of the example app, events on the console.
add_test(NAME fsw_exec_smoke
  COMMAND fsw --lockstep-seconds 3 --startup ../unit_tests/fsw/data/startup_heartbeat.toml
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
fsw_test_timeout(fsw_exec_smoke 60)
set_tests_properties(fsw_exec_smoke PROPERTIES
  PASS_REGULAR_EXPRESSION "heartbeat beat 3.*lockstep run complete: 600 minor frames")

# Executive table service end to end with the heartbeat app (EXEC.TABLE_*).
fsw_add_cpputest(NAME fsw_table_service_tests SOURCES test_table_service.cpp LIBS fsw_core heartbeat_app TIMEOUT 60)

# The generated docs (ICD, tables reference) must match what the code describes.
add_test(NAME docs_match_the_code
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_generated_docs.sh ${CMAKE_SOURCE_DIR} $<TARGET_FILE:fsw_dict>)
fsw_test_timeout(docs_match_the_code 60)
fsw_add_cpputest(NAME fsw_standard_app_tests SOURCES test_standard_app.cpp LIBS fsw_core TIMEOUT 60)
