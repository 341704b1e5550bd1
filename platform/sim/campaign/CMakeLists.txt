# Monte Carlo SIL campaign tool (build/bin/campaign).
if(TARGET sil_runner)
  add_executable(campaign campaign_main.cpp campaign_runs.cpp envelope_campaign.cpp fault_campaign.cpp plots.cpp rate_grid.cpp)
  target_include_directories(campaign PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(campaign PRIVATE sil_runner CLI11::CLI11 ${OpenCV_LIBS})
endif()
