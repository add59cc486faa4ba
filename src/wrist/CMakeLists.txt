swan_add_library(wrist
  SOURCES wrist.cpp wrist_ik.cpp wrist_fk.cpp wrist_statics.cpp thrust.cpp
  PUBLIC_DEPS swan::common)
