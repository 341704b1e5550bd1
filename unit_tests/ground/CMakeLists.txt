if(TARGET gnd_ground)
  fsw_add_cpputest(NAME gnd_tests
    SOURCES test_gnd.cpp
    LIBS gnd_ground
    TIMEOUT 60)
endif()
