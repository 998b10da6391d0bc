visform_test(test_estimation
  SOURCES
    test_high_gain_observer.cpp
    test_kalman_examples.cpp
    test_ukf_parameter_example.cpp
    test_hgo_example.cpp
    test_hosm_differentiator.cpp
    test_leader_velocity_dukf.cpp
  DEPS visform::estimation)
