swan_add_library(sim
  SOURCES sim.cpp
  PUBLIC_DEPS swan::plant swan::control)
