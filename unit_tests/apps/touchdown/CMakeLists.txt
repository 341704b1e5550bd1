fsw_add_cpputest(NAME ut_touchdown_logic SOURCES test_touchdown_logic.cpp test_pose_contact.cpp LIBS touchdown_logic TIMEOUT 60)
if(TARGET touchdown_app)
  fsw_add_cpputest(NAME ut_touchdown_app SOURCES test_touchdown_app.cpp LIBS touchdown_app TIMEOUT 60)
endif()
