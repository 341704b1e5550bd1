fsw_add_cpputest(NAME to_logic_tests
  SOURCES test_to_logic.cpp
  LIBS to_logic
  TIMEOUT 60)
