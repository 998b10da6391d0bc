find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc aruco)
find_package(apriltag REQUIRED)

visform_library(markers
  SOURCES src/octagon_geometry.cpp src/codebook.cpp src/family.cpp src/face_image.cpp
  DEPS visform::core Eigen3::Eigen opencv_core opencv_imgproc opencv_aruco
       apriltag::apriltag apriltag::apriltag-utils)
target_include_directories(visform_markers SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
