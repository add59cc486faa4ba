swan_add_test(control_guidance_test
  SOURCES attitude_test.cpp speed_test.cpp guidance_test.cpp docking_test.cpp path_test.cpp
          autopilot_test.cpp params_test.cpp reference_model_test.cpp docking_feasibility_test.cpp hold_aim_test.cpp
  LIBS swan::control)
