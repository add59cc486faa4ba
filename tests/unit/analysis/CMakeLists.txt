swan_add_test(analysis_test SOURCES lti_test.cpp servo_loop_test.cpp LIBS swan::analysis nlohmann_json::nlohmann_json)
