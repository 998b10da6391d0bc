# Pure parts of the distributed system: sim/world's physics and world, and the
# controller service's core (closed through the pure world, no DDS).
visform_test(test_world SOURCES test_physics.cpp test_world.cpp DEPS visform::world)
if(TARGET visform_controller_core)
  add_subdirectory(controller)
endif()
if(TARGET visform_vision_core)
  add_subdirectory(vision)
endif()
