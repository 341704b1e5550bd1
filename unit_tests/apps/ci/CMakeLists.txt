fsw_add_cpputest(NAME ci_logic_tests
  SOURCES test_ci_validator.cpp test_ci_auth.cpp
  LIBS ci_logic
  TIMEOUT 60)
