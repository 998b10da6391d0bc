# The libraries' results as wire messages (idl/), so that every process that
# sends one fills it the same way.
visform_library(messages
  SOURCES src/observation.cpp
  DEPS visform::vision visform::msgs)
