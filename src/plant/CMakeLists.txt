swan_add_library(plant
  SOURCES plant.cpp
  PUBLIC_DEPS swan::wrist)
