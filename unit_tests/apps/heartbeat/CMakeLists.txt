fsw_add_cpputest(NAME heartbeat_tests SOURCES test_heartbeat_logic.cpp test_heartbeat_app.cpp
  LIBS heartbeat_app TIMEOUT 60)
