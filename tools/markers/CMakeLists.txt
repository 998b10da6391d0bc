find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)

visform_program(visform-markers SOURCES markers_main.cpp png_dpi.cpp
  DEPS visform::markers visform::cli opencv_imgcodecs)

find_package(OpenCV 4 REQUIRED COMPONENTS imgproc)
visform_program(visform-render-snapshot SOURCES render_snapshot.cpp
  DEPS visform::render visform::cli opencv_imgcodecs opencv_imgproc)

if(VISFORM_BENCHMARKS)
  visform_program(visform-render-bench SOURCES render_bench.cpp
    DEPS visform::render visform::cli)
endif()
