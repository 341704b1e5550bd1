# Framework core suites (one executable per area keeps failures easy to locate).
fsw_add_cpputest(NAME fsw_msg_tests SOURCES test_msg.cpp LIBS fsw_core TIMEOUT 60)
