fsw_add_cpputest(NAME ut_pose_logic SOURCES test_pose_logic.cpp LIBS pose_logic TIMEOUT 60)
