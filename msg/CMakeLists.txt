# Every message on the bus, one header per app (ids, packet layouts, field dictionaries):
# any app, the platform, the ground and the tests include "msg/<app>_msgs.hpp" without
# reaching into another app's folder.
add_library(fsw_msgs INTERFACE)
target_include_directories(fsw_msgs INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(fsw_msgs INTERFACE fsw_devices)
