swan_add_library(plant
  SOURCES plant_model.cpp plant_step.cpp
  PUBLIC_DEPS swan::wrist)
