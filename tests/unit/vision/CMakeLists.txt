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
  visform_test(test_vision_render SOURCES test_observation.cpp test_implausible_robots.cpp DEPS visform::vision visform::render)
endif()

# The benchmark's scene generator (tools/vision_bench/scenes.cpp).
if(TARGET visform-vision-bench)
  visform_test(test_vision_bench_scenes
    SOURCES test_bench_scenes.cpp ${PROJECT_SOURCE_DIR}/tools/vision_bench/scenes.cpp
    DEPS visform::render)
  target_include_directories(test_vision_bench_scenes PRIVATE ${PROJECT_SOURCE_DIR}/tools/vision_bench)
endif()
