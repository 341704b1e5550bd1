fsw_add_cpputest(NAME to_logic_tests
  SOURCES test_to_logic.cpp
  LIBS to_logic
  TIMEOUT 60)

if(TARGET to_app)
  fsw_add_cpputest(NAME to_app_tests
    SOURCES test_to_app.cpp
    LIBS to_app platform_linux
    TIMEOUT 120)
endif()
