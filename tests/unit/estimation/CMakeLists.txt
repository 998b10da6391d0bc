visform_test(test_estimation
  SOURCES
    test_high_gain_observer.cpp
  DEPS visform::estimation)
