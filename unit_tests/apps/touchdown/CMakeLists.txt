fsw_add_cpputest(NAME ut_touchdown_logic SOURCES test_touchdown_logic.cpp LIBS touchdown_logic TIMEOUT 60)
