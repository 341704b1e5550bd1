fsw_add_cpputest(NAME ut_control_logic SOURCES test_control_logic.cpp test_blind_descent.cpp LIBS control_logic TIMEOUT 60)
fsw_add_cpputest(NAME ut_control_app SOURCES test_control_app.cpp LIBS control_app TIMEOUT 60)
