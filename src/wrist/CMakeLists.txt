swan_add_library(wrist
  SOURCES wrist.cpp
  PUBLIC_DEPS swan::common)
