# Added from services/controller/CMakeLists.txt (the pure controller core,
# closed through the pure world of sim/world: no DDS, no processes).
visform_test(test_controller_core SOURCES test_controller_core.cpp
             DEPS visform::controller_core visform::world)
# The controller process against a world played by the test (DDS, one process).
if(TARGET visform-controller)
  visform_test(test_controller_service SOURCES test_controller_service.cpp DEPS visform::dds LABELS system)
  add_dependencies(test_controller_service visform-controller)
endif()
