swan_add_library(analysis
  SOURCES lti.cpp servo_loop.cpp loop_report.cpp
  PUBLIC_DEPS swan::sim
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
