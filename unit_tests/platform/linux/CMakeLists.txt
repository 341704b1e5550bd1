fsw_add_cpputest(NAME test_linux_udp SOURCES test_udp_socket.cpp LIBS platform_linux TIMEOUT 30)
