file(GLOB _vision_test_src ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(_vision_test_src AND TARGET vision_logic)
  fsw_add_cpputest(NAME vision_tests SOURCES ${_vision_test_src} LIBS vision_pair vision_synth vision_logic TIMEOUT 120 LABELS vision)
endif()
if(TARGET vision_logic AND TARGET fsw_alloc_probe AND TARGET vision_synth)
  fsw_add_cpputest(NAME vision_alloc_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/alloc/test_vision_alloc.cpp
                   LIBS vision_synth vision_logic fsw_alloc_probe TIMEOUT 60 LABELS vision)
endif()
if(TARGET vision_app)
  fsw_add_cpputest(NAME vision_app_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/app/test_vision_app.cpp
                   LIBS vision_app TIMEOUT 60 LABELS vision)
endif()
