add_library(fsw_test_support STATIC support/test_main.cpp)
target_link_libraries(fsw_test_support PUBLIC PkgConfig::CPPUTEST)
target_compile_definitions(fsw_test_support PUBLIC CPPUTEST_MEM_LEAK_DETECTION_DISABLED)
target_include_directories(fsw_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

# Suites mirror the source tree; each folder with a CMakeLists.txt is visited.
foreach(dir fsw lib platform apps ground)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
