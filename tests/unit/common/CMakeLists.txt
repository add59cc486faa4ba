swan_add_test(common_test SOURCES rotation_test.cpp decay_test.cpp small_angle_test.cpp format_random_test.cpp LIBS swan::common)
