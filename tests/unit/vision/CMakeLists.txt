visform_test(test_vision
  SOURCES
    test_so3.cpp
    test_pose.cpp
  DEPS visform::vision)
