# The vision service's pure core (services/vision/vision_core.hpp): no DDS.
visform_test(test_vision_core SOURCES test_pan_sweep.cpp DEPS visform::vision_core)
