fsw_add_cpputest(NAME test_linux_udp SOURCES test_udp_socket.cpp LIBS platform_linux TIMEOUT 30)
fsw_add_cpputest(NAME test_linux_can SOURCES test_can_dbc.cpp test_can_bus.cpp LIBS platform_linux TIMEOUT 30)
