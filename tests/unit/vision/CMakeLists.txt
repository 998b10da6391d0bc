visform_test(test_vision
  SOURCES
    test_so3.cpp
    test_pose.cpp
    test_threshold.cpp
    test_cross_ratio.cpp
    test_detector.cpp
  DEPS visform::vision)
