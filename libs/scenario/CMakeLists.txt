visform_library(scenario
  SOURCES src/scenario.cpp src/yaml_reader.cpp src/feasibility.cpp src/faults.cpp
  DEPS visform::core visform::formation visform::control visform::model yaml-cpp Eigen3::Eigen)

# The scenario's marker section as libs/markers types, shared by the world's
# cameras and the vision service so both use the same octagon. A target of
# its own: the scenario library itself does not pull in OpenCV.
add_library(visform_scenario_markers STATIC src/markers.cpp)
target_link_libraries(visform_scenario_markers PUBLIC visform::scenario visform::markers
                      PRIVATE visform_warnings)
add_library(visform::scenario_markers ALIAS visform_scenario_markers)
