# The telemetry recording format (.tlm): written by `gnd record` and the SIL runner, read by
# gnd replay, gnd plot and the console.
add_library(tlm_record STATIC tlm_record.cpp)
target_include_directories(tlm_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
