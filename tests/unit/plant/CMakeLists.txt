swan_add_test(plant_test
  SOURCES hull_test.cpp drive_test.cpp plant_test.cpp fault_test.cpp current_profile_test.cpp
          current_variation_test.cpp
  LIBS swan::plant)
swan_add_test(plant_alloc_test
  SOURCES plant_alloc_test.cpp
  LIBS swan::plant)
