fsw_add_cpputest(NAME estimation_nav_filter_tests SOURCES test_nav_filter.cpp LIBS estimation TIMEOUT 60)
