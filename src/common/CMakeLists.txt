swan_add_library(common
  SOURCES rotation.cpp error.cpp
  PUBLIC_DEPS Eigen3::Eigen)
