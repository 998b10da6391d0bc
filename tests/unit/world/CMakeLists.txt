# Pure parts of the distributed system: sim/world's physics, world and tick
# protocol (WorldCore), and the controller service's core (closed through the
# pure world, no DDS).
visform_test(test_world SOURCES test_physics.cpp test_world.cpp test_world_core.cpp test_delay_line.cpp test_fault_plan.cpp
             DEPS visform::world)
if(TARGET visform_controller_core)
  add_subdirectory(controller)
endif()
if(TARGET visform_vision_core)
  add_subdirectory(vision)
endif()
# The world process against robots played by the test (DDS, one process).
# opencv_core through visform::markers (its include path is public there).
visform_test(test_world_service SOURCES test_world_service.cpp DEPS visform::dds visform::markers
             LABELS system)
add_dependencies(test_world_service visform-world visform-sim)
# visform-world run alone: no services, bad command lines (no DDS in the test).
visform_test(test_world_cli SOURCES test_world_cli.cpp DEPS nlohmann_json::nlohmann_json
             LABELS system)
add_dependencies(test_world_cli visform-world)
# The world app's fault link (a source of the program, not of a library).
visform_test(test_fault_link SOURCES test_fault_link.cpp ${PROJECT_SOURCE_DIR}/sim/world/app/fault_link.cpp
             DEPS visform::core nlohmann_json::nlohmann_json)
target_include_directories(test_fault_link PRIVATE ${PROJECT_SOURCE_DIR}/sim/world/app)
