find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)

visform_program(visform-detect SOURCES detect_main.cpp annotate.cpp
  DEPS visform::vision visform::cli nlohmann_json::nlohmann_json opencv_imgcodecs opencv_videoio)
