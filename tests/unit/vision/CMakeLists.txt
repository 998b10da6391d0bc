visform_test(test_vision
  SOURCES
    test_so3.cpp
    test_pose.cpp
    test_threshold.cpp
    test_cross_ratio.cpp
    test_detector.cpp
  DEPS visform::vision)

# Formation variables and the render -> detect -> pose round trip need the
# synthetic camera.
if(TARGET visform::render)
  visform_test(test_vision_render SOURCES test_observation.cpp DEPS visform::vision visform::render)
endif()
