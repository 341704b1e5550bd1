# Placeholder until the framework core lands: the device interfaces every component shares.
add_library(fsw_devices INTERFACE)
target_include_directories(fsw_devices INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
