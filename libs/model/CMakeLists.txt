visform_library(model
  SOURCES src/unicycle.cpp src/polar_state.cpp src/first_order.cpp src/second_order.cpp src/dead_reckoning.cpp
  DEPS visform::core Eigen3::Eigen)
