find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc aruco)
visform_test(test_render
  SOURCES test_camera.cpp test_renderer.cpp test_effects.cpp test_families.cpp
          tsan_suppressions.cpp
  DEPS visform::render visform::markers opencv_imgproc opencv_aruco)
