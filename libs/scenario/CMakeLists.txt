# Scenario needs only control's configuration headers; link the library when
# it is there (it holds the leader laws that programs build from a scenario).
if(TARGET visform::control)
  set(_control visform::control)
else()
  add_library(visform_control_config INTERFACE)
  target_include_directories(visform_control_config INTERFACE ${PROJECT_SOURCE_DIR}/libs/control/include)
  set(_control visform_control_config)
endif()
visform_library(scenario
  SOURCES src/scenario.cpp src/yaml_reader.cpp
  DEPS visform::core visform::formation ${_control} yaml-cpp Eigen3::Eigen)
