fsw_add_cpputest(NAME message_layout_tests SOURCES test_message_layout.cpp LIBS app_registry TIMEOUT 60)
