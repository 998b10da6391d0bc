# The vision service's pure core (services/vision/vision_core.hpp): no DDS.
visform_test(test_vision_core SOURCES test_pan_sweep.cpp test_frame_check.cpp test_roi.cpp
             test_pan_two_leaders.cpp DEPS visform::vision_core)
# test_roi and test_pan_two_leaders draw marker faces with the vision tests' synthetic scenes.
target_include_directories(test_vision_core PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/vision)
# The vision process against a world played by the test (DDS, one process).
if(TARGET visform-vision)
  visform_test(test_vision_service SOURCES test_vision_service.cpp DEPS visform::dds visform::vision LABELS system)
  # face_scene.hpp of the vision tests; test_match.hpp of the DDS tests.
  target_include_directories(test_vision_service PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/vision
                             ${PROJECT_SOURCE_DIR}/tests/unit/dds)
  add_dependencies(test_vision_service visform-vision)
endif()
