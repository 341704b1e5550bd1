fsw_add_cpputest(NAME test_linux_udp SOURCES test_udp_socket.cpp LIBS platform_linux TIMEOUT 30)
fsw_add_cpputest(NAME test_linux_can SOURCES test_can_dbc.cpp test_can_bus.cpp LIBS platform_linux TIMEOUT 30)
fsw_add_cpputest(NAME test_linux_gpio SOURCES test_motor_switch.cpp LIBS platform_linux TIMEOUT 30)
fsw_add_cpputest(NAME test_linux_pose SOURCES test_pose_udp.cpp LIBS platform_linux TIMEOUT 30)
fsw_add_cpputest(NAME test_linux_camera SOURCES test_camera.cpp LIBS platform_linux ${OpenCV_LIBS} TIMEOUT 60)
fsw_add_cpputest(NAME test_linux_cpu_affinity SOURCES test_cpu_affinity.cpp LIBS platform_linux TIMEOUT 30)
fsw_add_cpputest(NAME test_linux_bench_link SOURCES test_bench_link.cpp LIBS platform_linux TIMEOUT 30)
if(TARGET platform_linux_exec)
  fsw_add_cpputest(NAME test_linux_drivers SOURCES test_driver_set.cpp LIBS platform_linux_exec TIMEOUT 30)
  fsw_add_cpputest(NAME test_linux_driver_health SOURCES test_driver_health.cpp LIBS platform_linux_exec TIMEOUT 30)
  fsw_add_cpputest(NAME test_linux_preflight SOURCES test_preflight.cpp LIBS platform_linux_exec TIMEOUT 30)
endif()
if(TARGET platform_linux_exec)
  fsw_add_cpputest(NAME test_linux_bench_runner SOURCES test_bench_runner.cpp LIBS platform_linux_exec platform_linux_bench TIMEOUT 30)
  fsw_add_cpputest(NAME test_linux_stall_monitor SOURCES test_stall_monitor.cpp LIBS platform_linux_bench platform_linux TIMEOUT 30)
endif()
# Two-process HIL test: kill bench_sim mid-flight, fsw must go to its pose-loss safe state.
if(TARGET bench_sim AND TARGET fsw)
  add_test(NAME hil_kill_bench_test
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_kill_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  # Real time with two processes at 1 kHz: never next to another test on a 2-core CI machine.
  set_tests_properties(hil_kill_bench_test PROPERTIES LABELS hil RUN_SERIAL TRUE)
  fsw_test_timeout(hil_kill_bench_test 180)
  # The bench cuts its link on a schedule ([[faults]] link_loss) and restores it: two flights.
  add_test(NAME hil_link_cut_test
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_link_cut_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(hil_link_cut_test PROPERTIES LABELS hil RUN_SERIAL TRUE)
  fsw_test_timeout(hil_link_cut_test 400)
  if(FSW_SANITIZE)
    # An instrumented bench_sim rarely holds real time (the renderer alone runs several times
    # slower), and it says so: "REAL TIME NOT HELD", with its lateness figures, in the bench
    # log that a failing run prints. Such a failure says nothing about the flight software, so
    # ctest reports it skipped (a run that passes is still a pass).
    set_tests_properties(hil_kill_bench_test hil_link_cut_test PROPERTIES SKIP_REGULAR_EXPRESSION "REAL TIME NOT HELD")
  endif()
endif()
# The bench ground's telemetry reading (touchdown edges, cut path, sequence gaps).
if(TARGET platform_linux_hil)
  fsw_add_cpputest(NAME test_linux_hil_telemetry SOURCES test_hil_telemetry.cpp LIBS platform_linux_hil TIMEOUT 30)
endif()
