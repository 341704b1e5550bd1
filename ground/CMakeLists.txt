# ground/: the gnd tool (build/bin/gnd). gnd_ground is the testable library part.
if(TARGET fsw_core AND TARGET platform_linux AND TARGET ci_app AND TARGET to_app)
  add_library(gnd_ground STATIC gnd_codec.cpp gnd_record.cpp gnd_tool.cpp gnd_dict.cpp gnd_flood.cpp)
  target_include_directories(gnd_ground PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(gnd_ground PUBLIC ci_logic to_logic ci_app to_app fsw_core platform_linux
                        opencv_core opencv_imgproc opencv_imgcodecs)
  if(TARGET app_registry)
    # Same registry as build/bin/fsw: the dictionary is the flight configuration's own.
    target_link_libraries(gnd_ground PUBLIC app_registry)
    target_compile_definitions(gnd_ground PRIVATE GND_HAVE_REGISTRY=1)
  endif()
  add_executable(gnd gnd_main.cpp)
  target_link_libraries(gnd PRIVATE gnd_ground CLI11::CLI11)
endif()
