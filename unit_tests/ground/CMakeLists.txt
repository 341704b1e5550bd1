if(TARGET gnd_ground)
  fsw_add_cpputest(NAME gnd_tests
    SOURCES test_gnd.cpp test_gnd_tlm_view.cpp test_gnd_console.cpp
    LIBS gnd_ground
    TIMEOUT 60)
endif()
# gnd serve in headless chromium against a real-time SIL flight (console_browser_test.py).
if(TARGET gnd AND TARGET fsw)
  add_test(NAME console_browser_test
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/console_browser_test.py ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  # A real-time flight: never next to another test on a 2-core machine.
  set_tests_properties(console_browser_test PROPERTIES LABELS "browser;console" RUN_SERIAL TRUE)
  fsw_test_timeout(console_browser_test 240)
endif()
