fsw_add_cpputest(NAME test_logger_logic SOURCES test_log_store.cpp LIBS logger_logic platform_linux ${OpenCV_LIBS} TIMEOUT 60)
if(TARGET logger_app)
  fsw_add_cpputest(NAME test_logger_app SOURCES test_logger_app.cpp LIBS logger_app platform_linux ${OpenCV_LIBS} TIMEOUT 60)
endif()
