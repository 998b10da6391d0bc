visform_library(core
  SOURCES src/angles.cpp src/se2.cpp src/rng.cpp src/scheduling.cpp src/atomic_file.cpp
  DEPS Eigen3::Eigen)
