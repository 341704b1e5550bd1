fsw_add_cpputest(NAME ut_autonomy_logic SOURCES test_autonomy_logic.cpp LIBS autonomy_logic TIMEOUT 60)
if(TARGET autonomy_app)
  fsw_add_cpputest(NAME ut_autonomy_app SOURCES test_autonomy_app.cpp LIBS autonomy_app TIMEOUT 60)
endif()
