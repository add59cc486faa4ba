swan_add_library(analysis
  SOURCES lti.cpp servo_loop.cpp loop_report.cpp trim.cpp hover_trim.cpp vehicle_linear.cpp attitude_loops.cpp attitude_margins.cpp attitude_tune.cpp servo_tune.cpp linearization_report.cpp all_loops.cpp speed_roll_loops.cpp
  PUBLIC_DEPS swan::sim
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
