visform_library(estimation
  SOURCES
    src/high_gain_observer.cpp
    src/model_functions.cpp
    src/unscented_transform.cpp
    src/ekf.cpp
    src/ukf.cpp
    src/ukf_parameter_estimator.cpp
    src/dual_ukf.cpp
    src/hosm_differentiator.cpp
    src/leader_velocity_dukf.cpp
  DEPS visform::core visform::model Eigen3::Eigen)
