# ground/: the gnd tool (build/bin/gnd). gnd_ground is the testable library part.
if(TARGET fsw_core AND TARGET platform_linux AND TARGET ci_app AND TARGET to_app)
  # gnd serve's HTTP server: Debian's cpp-httplib (libcpp-httplib-dev, built as a shared library).
  pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
  # The console page (ground/console/) is embedded into gnd at build time.
  set(GND_CONSOLE_ASSETS ${CMAKE_CURRENT_SOURCE_DIR}/console/index.html ${CMAKE_CURRENT_SOURCE_DIR}/console/console.css
      ${CMAKE_CURRENT_SOURCE_DIR}/console/console.js ${CMAKE_CURRENT_SOURCE_DIR}/console/plots.js
      ${CMAKE_CURRENT_SOURCE_DIR}/console/panels.js)
  set(GND_CONSOLE_ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/gnd_console_assets.cpp)
  add_custom_command(OUTPUT ${GND_CONSOLE_ASSETS_CPP}
    COMMAND ${CMAKE_COMMAND} "-DASSETS=${GND_CONSOLE_ASSETS}" -DOUT=${GND_CONSOLE_ASSETS_CPP}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/console/embed_assets.cmake
    DEPENDS ${GND_CONSOLE_ASSETS} ${CMAKE_CURRENT_SOURCE_DIR}/console/embed_assets.cmake
    COMMENT "Embedding the console page"
    VERBATIM)
  add_library(gnd_ground STATIC gnd_codec.cpp gnd_tool.cpp gnd_dict.cpp gnd_flood.cpp
              gnd_segment.cpp gnd_tlm_view.cpp gnd_console.cpp gnd_console_dict.cpp
              gnd_serve.cpp gnd_serve_cmd.cpp gnd_serve_replay.cpp ${GND_CONSOLE_ASSETS_CPP})
  target_include_directories(gnd_ground PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(gnd_ground PUBLIC tlm_record ci_logic to_logic ci_app to_app fsw_core platform_linux
                        opencv_core opencv_imgproc opencv_imgcodecs PkgConfig::HTTPLIB)
  if(TARGET app_registry)
    # Same registry as build/bin/fsw: the dictionary is the flight configuration's own.
    target_link_libraries(gnd_ground PUBLIC app_registry)
    target_compile_definitions(gnd_ground PRIVATE GND_HAVE_REGISTRY=1)
  endif()
  add_executable(gnd gnd_main.cpp)
  target_link_libraries(gnd PRIVATE gnd_ground CLI11::CLI11)
endif()
