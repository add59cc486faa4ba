swan_add_library(common
  SOURCES rotation.cpp error.cpp bounds_check.cpp format.cpp
  PUBLIC_DEPS Eigen3::Eigen)
