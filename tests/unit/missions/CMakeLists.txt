swan_add_test(missions_test SOURCES missions_test.cpp accuracy_test.cpp dock_current_test.cpp LIBS swan::sim swan::io)
target_compile_definitions(missions_test PRIVATE SWAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
