swan_add_test(sim_test SOURCES sim_test.cpp determinism_test.cpp fault_mission_test.cpp sensors_test.cpp current_profile_scenario_test.cpp LIBS swan::sim swan::io)
swan_add_test(sensors_alloc_test SOURCES sensors_alloc_test.cpp LIBS swan::sim)
swan_add_test(mission_alloc_test SOURCES mission_alloc_test.cpp LIBS swan::sim swan::io)
swan_add_test(navigation_closed_loop_test SOURCES navigation_closed_loop_test.cpp LIBS swan::sim swan::io)
