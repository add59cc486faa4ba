swan_add_library(io
  SOURCES io.cpp
  PUBLIC_DEPS swan::sim
  PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json)
