fsw_add_cpputest(NAME ut_autonomy_logic SOURCES test_autonomy_logic.cpp LIBS autonomy_logic TIMEOUT 60)
