visform_library(scenario
  SOURCES src/scenario.cpp src/yaml_reader.cpp
  DEPS visform::core visform::formation visform::control yaml-cpp Eigen3::Eigen)
