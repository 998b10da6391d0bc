if(VISFORM_BENCHMARKS AND TARGET visform::render)
  if(NOT TARGET apriltag::apriltag)
    find_package(apriltag REQUIRED)
  endif()
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs aruco)
  visform_program(visform-vision-bench
    SOURCES bench_main.cpp scenes.cpp peers.cpp report.cpp
    DEPS visform::vision visform::render visform::cli nlohmann_json::nlohmann_json
         apriltag::apriltag opencv_aruco opencv_imgcodecs)
endif()
