swan_add_library(analysis
  SOURCES trim.cpp vehicle_linear.cpp attitude_loops.cpp
  PUBLIC_DEPS swan::sim)
