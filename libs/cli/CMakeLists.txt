# The command line and exit codes every program shares (visform::cli::Program).
find_package(CLI11 REQUIRED)
visform_library(cli
  SOURCES src/program.cpp src/robot_service.cpp
  DEPS visform::core CLI11::CLI11)
