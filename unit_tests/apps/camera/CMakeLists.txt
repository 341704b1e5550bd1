if(TARGET camera_logic)
  fsw_add_cpputest(NAME camera_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_pose_interp.cpp LIBS camera_logic TIMEOUT 30
                   LABELS camera)
endif()
