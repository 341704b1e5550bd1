# The onboard state estimator (error-state EKF: IMU propagation; range, barometer and
# body-velocity updates). Pure logic, no bus inside; the pose app's onboard mode runs it.
add_library(estimation STATIC nav_filter.cpp)
target_include_directories(estimation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
target_link_libraries(estimation PUBLIC fsw_core fsw_devices Eigen3::Eigen)
