# The embedded controller: depends on wrist and common only, never on plant.
swan_add_library(control
  SOURCES control.cpp
  PUBLIC_DEPS swan::wrist)
