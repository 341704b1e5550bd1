file(GLOB _vision_test_src ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(_vision_test_src AND TARGET vision_logic)
  fsw_add_cpputest(NAME vision_tests SOURCES ${_vision_test_src} LIBS vision_synth vision_logic TIMEOUT 120 LABELS vision)
endif()
