visform_library(formation SOURCES src/graph.cpp src/shape.cpp DEPS visform::core)
