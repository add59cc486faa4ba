# Thrust-vector control: allocation, torque balance, servo loops (docs/control-tvc.md).
swan_add_test(control_tvc_test
  SOURCES allocation_test.cpp torque_balance_test.cpp servo_test.cpp tvc_test.cpp drive_monitor_test.cpp
  LIBS swan::control)
# Closed loop of one servo against the plant's DC drive (Karnopp friction).
swan_add_test(control_tvc_servo_loop_test
  SOURCES servo_closed_loop_test.cpp open_loop_plant_test.cpp
  LIBS swan::control swan::plant)
# The embedded boundary: control links and runs without swan::plant.
swan_add_test(control_tvc_standalone_test
  SOURCES control_only_test.cpp onboard_test.cpp
  LIBS swan::control)
target_compile_definitions(control_tvc_standalone_test PRIVATE SWAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
