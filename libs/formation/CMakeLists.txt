visform_library(formation SOURCES src/graph.cpp DEPS visform::core)
