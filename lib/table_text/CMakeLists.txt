# Edits of table files as text (one key's value, section-aware): used by the SIL runner, the
# HIL bench's table preparation and the tests that load a variant of a flight table.
add_library(table_text STATIC table_text.cpp)
target_include_directories(table_text PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
