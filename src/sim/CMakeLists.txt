swan_add_library(sim
  SOURCES scenario.cpp simulation.cpp metrics.cpp accuracy.cpp sensors.cpp
  PUBLIC_DEPS swan::plant swan::control swan::nav)
