swan_add_test(wrist_test
  SOURCES wrist_kinematics_test.cpp wrist_model_test.cpp wrist_statics_test.cpp thrust_test.cpp held_joint_test.cpp
  LIBS swan::wrist)
