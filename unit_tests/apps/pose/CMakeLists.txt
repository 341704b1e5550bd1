fsw_add_cpputest(NAME ut_pose_logic SOURCES test_pose_logic.cpp LIBS pose_logic TIMEOUT 60)
if(TARGET pose_app)
  fsw_add_cpputest(NAME ut_pose_app SOURCES test_pose_app.cpp LIBS pose_app TIMEOUT 30)
endif()
