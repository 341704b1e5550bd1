# apps/ci: command ingest. ci_logic is pure (validation, authentication, keys, counters);
# ci_app is the shell that wires it to UDP, the bus, tables and the schedule.
add_library(ci_logic STATIC
  ci_auth.cpp
  ci_validator.cpp)
target_link_libraries(ci_logic PUBLIC fsw_msgs)
target_include_directories(ci_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ci_logic PUBLIC PkgConfig::SODIUM)
if(TARGET fsw_core)
  target_link_libraries(ci_logic PUBLIC fsw_core)
else()
  target_link_libraries(ci_logic PUBLIC fsw_devices)
endif()

# Fuzz target for the ingest parser (make fuzz; bounded run in make test via
# unit_tests/apps/ci/run_ci_fuzz.sh).
fsw_add_fuzzer(NAME ci_ingest_fuzzer
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/ci_ingest_fuzzer.cpp ${CMAKE_CURRENT_SOURCE_DIR}/ci_auth.cpp ${CMAKE_CURRENT_SOURCE_DIR}/ci_validator.cpp
          ${CMAKE_SOURCE_DIR}/fsw/src/msg.cpp
  LIBS PkgConfig::SODIUM fsw_devices
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET ci_ingest_fuzzer)
  target_include_directories(ci_ingest_fuzzer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

if(TARGET fsw_core AND TARGET platform_linux)
  add_library(ci_app STATIC ci_app.cpp ci_table.cpp)
  target_link_libraries(ci_app PUBLIC ci_logic fsw_core)
endif()
