# Shared build helpers. One way to add a test, a benchmark, a fuzzer.

# _fsw_reaches_non_flight(<out> <targets...>): TRUE when any of the targets, or any library
# they link (followed through LINK_LIBRARIES and INTERFACE_LINK_LIBRARIES), is defined under a
# folder the flight executable never links: the simulator (platform/sim) or the ground tool.
function(_fsw_reaches_non_flight out)
  set(pending ${ARGN})
  set(seen "")
  set(result FALSE)
  set(guard 0)
  while(pending AND guard LESS 2000)  # bounded: a few hundred targets at most
    math(EXPR guard "${guard} + 1")
    list(POP_FRONT pending t)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" t "${t}")
    if(NOT TARGET "${t}" OR "${t}" IN_LIST seen)
      continue()
    endif()
    list(APPEND seen "${t}")
    get_target_property(imported "${t}" IMPORTED)
    if(imported)
      continue()
    endif()
    get_target_property(dir "${t}" SOURCE_DIR)
    file(RELATIVE_PATH rel "${CMAKE_SOURCE_DIR}" "${dir}")
    if(rel MATCHES "^(platform/sim|ground)(/|$)")
      set(result TRUE)
      break()
    endif()
    foreach(prop LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
      get_target_property(deps "${t}" ${prop})
      if(deps)
        list(APPEND pending ${deps})
      endif()
    endforeach()
  endwhile()
  set(${out} ${result} PARENT_SCOPE)
endfunction()

# Sanitizer builds: instrumented code runs slower than the release build the time limits are
# set for (ASan + UBSan about 2-4 times; ThreadSanitizer 5-15 times: shadow memory and
# happens-before bookkeeping on every access), so every test's limit is multiplied by this
# factor, and ThreadSanitizer gets its options (the documented suppressions for uninstrumented
# libraries only, cmake/sanitizers/tsan.supp) in every test's environment, scripts included:
# a SIL run reaches libgdal through cv::imread whether a CppUTest suite or a script starts it.
if(FSW_SANITIZE MATCHES "thread")
  set(FSW_SANITIZE_TIMEOUT_FACTOR 10)
elseif(FSW_SANITIZE)
  set(FSW_SANITIZE_TIMEOUT_FACTOR 4)
else()
  set(FSW_SANITIZE_TIMEOUT_FACTOR 1)
endif()
set(FSW_TSAN_OPTIONS "suppressions=${CMAKE_SOURCE_DIR}/cmake/sanitizers/tsan.supp:second_deadlock_stack=1:halt_on_error=1")

# fsw_test_timeout(<test> <seconds>): the one way a test gets its time limit (seconds as in the
# release build), scaled for sanitizer builds, with the sanitizer options in its environment.
function(fsw_test_timeout test seconds)
  math(EXPR _limit "${seconds} * ${FSW_SANITIZE_TIMEOUT_FACTOR}")
  set_tests_properties(${test} PROPERTIES TIMEOUT ${_limit})
  if(FSW_SANITIZE MATCHES "thread")
    set_property(TEST ${test} APPEND PROPERTY ENVIRONMENT "TSAN_OPTIONS=${FSW_TSAN_OPTIONS}")
  endif()
endfunction()

# fsw_add_cpputest(NAME <name> SOURCES <files...> LIBS <targets...> [TIMEOUT s] [LABELS l...])
# Builds a CppUTest executable (with the shared main in unit_tests/support) and registers it
# with CTest. Tests run from the source root so relative paths to tables/ resolve.
# A suite that reaches neither the simulator nor the ground tool also gets the label `flight`
# and is a dependency of the `flight_tests` target: the set `make test ARCH=arm64` cross-builds
# and runs under qemu (ctest -L flight). Cross-built suites run under CMAKE_CROSSCOMPILING_EMULATOR
# and get FSW_EMULATED_TIMEOUT_FACTOR times their time limit.
set(FSW_EMULATED_TIMEOUT_FACTOR 10 CACHE STRING "Time-limit factor for tests run under an emulator (qemu-user)")
# Test cases that cannot pass under qemu-user because the emulator lacks a kernel interface the
# case measures (not because the code differs on aarch64); "suite|case|why". Each is left out with
# CppUTest's -xn only when the suites run under CMAKE_CROSSCOMPILING_EMULATOR.
set(FSW_EMULATOR_EXCLUDED_CASES
  "ci_app_tests|KernelQueueOverflowIsCountedAndReported|qemu-user refuses setsockopt(SO_RXQ_OVFL) (ENOPROTOOPT), so the kernel's drop counter never arrives: ci reports that as an INFO event and counts nothing, as designed")
if(NOT TARGET flight_tests)
  add_custom_target(flight_tests)
endif()
function(fsw_add_cpputest)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE fsw_test_support ${T_LIBS})
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  set(_args -v)
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    foreach(_entry ${FSW_EMULATOR_EXCLUDED_CASES})
      string(REPLACE "|" ";" _parts "${_entry}")
      list(GET _parts 0 _suite)
      list(GET _parts 1 _case)
      if(_suite STREQUAL T_NAME)
        list(APPEND _args -xn ${_case})
      endif()
    endforeach()
  endif()
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} ${_args} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    math(EXPR T_TIMEOUT "${T_TIMEOUT} * ${FSW_EMULATED_TIMEOUT_FACTOR}")
  endif()
  set_tests_properties(${T_NAME} PROPERTIES ENVIRONMENT "FSW_SOURCE_ROOT=${CMAKE_SOURCE_DIR};FSW_BUILD_DIR=${CMAKE_BINARY_DIR}")
  fsw_test_timeout(${T_NAME} ${T_TIMEOUT})
  file(RELATIVE_PATH _rel "${CMAKE_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}")
  _fsw_reaches_non_flight(_non_flight ${T_LIBS})
  if(NOT _non_flight AND NOT _rel MATCHES "^unit_tests/(platform/sim|ground)(/|$)")
    list(APPEND T_LABELS flight)
    add_dependencies(flight_tests ${T_NAME})
  endif()
  if(T_LABELS)
    set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()

# fsw_add_benchmark(NAME <target> JSON <file.json> SOURCES <files...> LIBS <targets...>)
# 'make bench' runs every registered benchmark and writes build/bench/<file.json>.
function(fsw_add_benchmark)
  cmake_parse_arguments(B "" "NAME;JSON" "SOURCES;LIBS" ${ARGN})
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE benchmark::benchmark ${B_LIBS})
  set_target_properties(${B_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/benchmarks)
  set_property(GLOBAL APPEND PROPERTY FSW_BENCHMARKS "${B_NAME}|${B_JSON}")
endfunction()

# The fuzz build (make fuzz, build-fuzz/, clang): every library is compiled with coverage
# feedback and ASan+UBSan, not only the harness, so libFuzzer sees the code under test.
# Executables link the sanitizer runtimes; fuzzers add libFuzzer's main (fsw_add_fuzzer).
# Optimised with debug info whatever the build type: -O2 comes after the build type's flags on
# the command line, so it wins over Debug's default -O0, and make fuzz's Debug build type keeps
# NDEBUG undefined (every assertion of a library stays on). The sanitizers and the coverage
# instrumentation see every access and edge the optimiser keeps; an -O0 tree runs the parsers
# several times slower for no extra finding.
if(FSW_FUZZ)
  add_compile_options(-O2 -g -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# fsw_add_fuzzer(NAME <target> SOURCES <files...> LIBS <targets...> [INCLUDES <dirs...>])
# Fuzz build: a libFuzzer executable, run by make fuzz on fsw/fuzz/corpus/<name> (seeds kept
# in the tree; new inputs go to build-fuzz/corpus/<name>). Every other build: <name>_replay,
# the same harness under a plain main that runs every seed once, registered as a test so
# make test replays the corpus (and finds a crash the fuzzer found once it is a seed).
function(fsw_add_fuzzer)
  cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS;INCLUDES" ${ARGN})
  set(corpus ${CMAKE_SOURCE_DIR}/fsw/fuzz/corpus/${F_NAME})
  if(FSW_FUZZ)
    add_executable(${F_NAME} ${F_SOURCES})
    target_compile_options(${F_NAME} PRIVATE -fsanitize=fuzzer)
    target_link_options(${F_NAME} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${F_NAME} PRIVATE ${F_LIBS})
    target_include_directories(${F_NAME} PRIVATE ${CMAKE_SOURCE_DIR}/fsw/fuzz ${F_INCLUDES})
    set_property(GLOBAL APPEND PROPERTY FSW_FUZZERS ${F_NAME})
    set_property(GLOBAL PROPERTY FSW_FUZZ_CORPUS_${F_NAME} ${corpus})
    return()
  endif()
  if(FSW_FLIGHT)
    return()
  endif()
  add_executable(${F_NAME}_replay ${F_SOURCES} ${CMAKE_SOURCE_DIR}/fsw/fuzz/replay_main.cpp)
  target_link_libraries(${F_NAME}_replay PRIVATE ${F_LIBS})
  target_include_directories(${F_NAME}_replay PRIVATE ${CMAKE_SOURCE_DIR}/fsw/fuzz ${F_INCLUDES})
  set_target_properties(${F_NAME}_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME fuzz_replay_${F_NAME} COMMAND ${F_NAME}_replay ${corpus} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(fuzz_replay_${F_NAME} PROPERTIES LABELS fuzz)
  fsw_test_timeout(fuzz_replay_${F_NAME} 120)
endfunction()
