fsw_add_cpputest(NAME ci_logic_tests
  SOURCES test_ci_validator.cpp test_ci_auth.cpp
  LIBS ci_logic
  TIMEOUT 60)

if(TARGET ci_app)
  fsw_add_cpputest(NAME ci_app_tests
    SOURCES test_ci_app.cpp
    LIBS ci_app platform_linux
    TIMEOUT 300)
endif()

# Bounded fuzz run of the ingest parser inside make test (libFuzzer needs clang).
find_program(FSW_CLANGXX clang++)
if(FSW_CLANGXX)
  add_test(NAME ci_ingest_fuzz_bounded
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_ci_fuzz.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/fuzz-ci 20)
  set_tests_properties(ci_ingest_fuzz_bounded PROPERTIES LABELS fuzz)
  fsw_test_timeout(ci_ingest_fuzz_bounded 180)
endif()
