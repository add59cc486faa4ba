swan_add_library(plant
  SOURCES plant_model.cpp plant_step.cpp drive.cpp hull.cpp current.cpp propeller.cpp wrist_loads.cpp
  PUBLIC_DEPS swan::wrist)
