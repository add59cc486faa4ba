swan_add_library(common
  SOURCES rotation.cpp error.cpp bounds_check.cpp
  PUBLIC_DEPS Eigen3::Eigen)
