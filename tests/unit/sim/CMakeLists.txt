swan_add_test(sim_test SOURCES sim_test.cpp determinism_test.cpp fault_mission_test.cpp LIBS swan::sim swan::io)
