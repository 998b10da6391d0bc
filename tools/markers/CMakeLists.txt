find_package(CLI11 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)

visform_program(visform-markers SOURCES markers_main.cpp png_dpi.cpp
  DEPS visform::markers CLI11::CLI11 opencv_imgcodecs)

if(VISFORM_BENCHMARKS)
  visform_program(visform-render-bench SOURCES render_bench.cpp
    DEPS visform::render CLI11::CLI11)
endif()
