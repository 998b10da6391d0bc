visform_library(control
  SOURCES src/follower.cpp src/spec_follower.cpp src/formation_law.cpp src/backstepping.cpp
          src/relative_estimator.cpp src/leader.cpp src/string_reference.cpp
          src/safety_filter.cpp
  DEPS visform::model visform::estimation visform::core Eigen3::Eigen)
