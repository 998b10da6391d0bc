# The world process (docs/architecture.md §1): Bullet physics, renderer, clock, ground truth.
# visform::world is the pure part (no DDS): the physics, the World and the
# tick protocol (WorldCore), unit-tested in tests/unit/world. app/ is the
# process and stays private to it.

# Double-precision Bullet (PLATFORM-NOTES): point CMake's FindBullet at the
# -float64 libraries; Debian's BulletConfig.cmake is broken, so module mode.
foreach(_lib IN ITEMS DYNAMICS:BulletDynamics COLLISION:BulletCollision MATH:LinearMath SOFTBODY:BulletSoftBody)
  string(REPLACE ":" ";" _pair ${_lib})
  list(GET _pair 0 _var)
  list(GET _pair 1 _name)
  find_library(BULLET_${_var}_LIBRARY NAMES ${_name}-float64 ${_name})
endforeach()
find_package(Bullet MODULE REQUIRED)
find_package(CLI11 REQUIRED)

visform_library(world
  SOURCES src/physics.cpp src/pan_joint.cpp src/oracle.cpp src/world.cpp src/run_record.cpp
          src/window.cpp src/world_core.cpp src/fault_plan.cpp
  DEPS visform::core visform::model visform::control visform::scenario)
target_include_directories(visform_world SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_compile_definitions(visform_world PRIVATE BT_USE_DOUBLE_PRECISION)
target_link_libraries(visform_world PRIVATE ${BULLET_LIBRARIES})

visform_program(visform-world
  SOURCES app/main.cpp app/world_app.cpp app/scenario_setup.cpp app/camera_stage.cpp
          app/frame_pipeline.cpp app/robot_io.cpp app/fault_link.cpp app/world_faults.cpp
  DEPS visform::world visform::scenario visform::scenario_markers visform::metrics visform::dds
       visform::messages visform::render visform::cli nlohmann_json::nlohmann_json)
