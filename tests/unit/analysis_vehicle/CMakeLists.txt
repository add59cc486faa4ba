swan_add_test(analysis_vehicle_test
  SOURCES trim_test.cpp hover_trim_test.cpp vehicle_linear_test.cpp attitude_loops_test.cpp attitude_sim_test.cpp attitude_margins_test.cpp attitude_tune_test.cpp servo_tune_test.cpp speed_roll_margins_test.cpp roll_sim_test.cpp
  LIBS swan::analysis swan::io nlohmann_json::nlohmann_json)
