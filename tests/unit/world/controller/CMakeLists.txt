# Added from services/controller/CMakeLists.txt (the pure controller core,
# closed through the pure world of sim/world: no DDS, no processes).
visform_test(test_controller_core SOURCES test_controller_core.cpp
             DEPS visform::controller_core visform::world)
# The controller process against a world played by the test (DDS, one process).
if(TARGET visform-controller)
  visform_test(test_controller_service SOURCES test_controller_service.cpp DEPS visform::dds LABELS system)
  # test_match.hpp: the wait for both sides of a match, shared with the DDS tests.
  target_include_directories(test_controller_service PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/dds)
  add_dependencies(test_controller_service visform-controller)
endif()
