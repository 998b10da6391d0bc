add_library(visform_control_loop STATIC closed_loop.cpp)
target_link_libraries(visform_control_loop PUBLIC visform::control visform::model PRIVATE visform_warnings)

visform_test(test_control
  SOURCES test_formation_law.cpp test_relative_estimator.cpp test_backstepping.cpp test_string_reference.cpp
          test_follower_lf.cpp test_follower_2lf.cpp test_follower_safety.cpp
          test_safety_filter.cpp
  DEPS visform_control_loop visform::control)
