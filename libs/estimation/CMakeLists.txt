visform_library(estimation
  SOURCES
    src/high_gain_observer.cpp
  DEPS visform::core Eigen3::Eigen)
