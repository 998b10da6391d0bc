find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)


visform_library(vision
  SOURCES
    src/so3.cpp
    src/pose.cpp
    src/posit.cpp
    src/pra.cpp
    src/lowe.cpp
    src/threshold.cpp
    src/cross_ratio.cpp
    src/quad_detector.cpp
    src/code_reader.cpp
    src/detector.cpp
    src/observation.cpp
  DEPS visform::core visform::markers Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d)
target_include_directories(visform_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
