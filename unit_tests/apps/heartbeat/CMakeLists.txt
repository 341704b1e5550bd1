fsw_add_cpputest(NAME heartbeat_tests SOURCES test_heartbeat_logic.cpp test_heartbeat_app.cpp
  LIBS heartbeat_app TIMEOUT 60)
add_test(NAME heartbeat_app_guide_matches
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_app_guide.sh ${CMAKE_SOURCE_DIR})
