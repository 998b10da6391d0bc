visform_test(test_estimation
  SOURCES
    test_high_gain_observer.cpp
    test_kalman_examples.cpp
  DEPS visform::estimation)
