if(TARGET test_world)
  return()
endif()
visform_test(test_world SOURCES test_physics.cpp test_world.cpp DEPS visform::world)
