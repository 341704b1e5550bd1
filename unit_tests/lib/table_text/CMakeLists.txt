fsw_add_cpputest(NAME ut_table_text SOURCES test_table_text.cpp LIBS table_text fsw_core TIMEOUT 60)
