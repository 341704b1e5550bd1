# Monte Carlo SIL campaign tool (build/bin/campaign).
if(TARGET sil_runner)
  # The envelope variant's ranges, draws and bins (a library so its fairness has a unit suite).
  add_library(campaign_envelope STATIC envelope_campaign.cpp plots.cpp)
  target_include_directories(campaign_envelope PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(campaign_envelope PUBLIC run_scoring sim_world ${OpenCV_LIBS})
  add_executable(campaign campaign_main.cpp campaign_runs.cpp fault_campaign.cpp rate_grid.cpp)
  target_include_directories(campaign PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(campaign PRIVATE campaign_envelope sil_runner CLI11::CLI11 ${OpenCV_LIBS})
endif()
