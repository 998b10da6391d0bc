find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)

visform_library(vision
  SOURCES
    src/so3.cpp
    src/pose.cpp
  DEPS visform::core Eigen3::Eigen ${OpenCV_LIBS})
target_include_directories(visform_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
