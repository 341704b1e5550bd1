if(TARGET camera_logic)
  fsw_add_cpputest(NAME camera_tests
                   SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_pose_interp.cpp ${CMAKE_CURRENT_SOURCE_DIR}/test_frame_demand.cpp
                   LIBS camera_logic TIMEOUT 30 LABELS camera)
endif()
if(TARGET camera_app)
  fsw_add_cpputest(NAME camera_app_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test_camera_app.cpp
                   LIBS camera_app TIMEOUT 30 LABELS camera)
endif()
