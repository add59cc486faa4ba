swan_add_library(sim
  SOURCES scenario.cpp simulation.cpp run_metrics.cpp run_summary.cpp telemetry_row.cpp metrics.cpp accuracy.cpp
          sensors.cpp
  PUBLIC_DEPS swan::plant swan::control swan::nav)
