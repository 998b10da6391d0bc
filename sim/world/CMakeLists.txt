# The world process (DESIGN §1): Bullet physics, renderer, clock, ground truth.
# visform::world is the pure part (no DDS), unit-tested in tests/unit/world.

# Double-precision Bullet (PLATFORM-NOTES): point CMake's FindBullet at the
# -float64 libraries; Debian's BulletConfig.cmake is broken, so module mode.
foreach(_lib IN ITEMS DYNAMICS:BulletDynamics COLLISION:BulletCollision MATH:LinearMath SOFTBODY:BulletSoftBody)
  string(REPLACE ":" ";" _pair ${_lib})
  list(GET _pair 0 _var)
  list(GET _pair 1 _name)
  find_library(BULLET_${_var}_LIBRARY NAMES ${_name}-float64 ${_name})
endforeach()
find_package(Bullet MODULE REQUIRED)

visform_library(world
  SOURCES src/physics.cpp src/pan_joint.cpp src/oracle.cpp src/world.cpp src/run_record.cpp
  DEPS visform::core visform::model nlohmann_json::nlohmann_json)
target_include_directories(visform_world SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_compile_definitions(visform_world PRIVATE BT_USE_DOUBLE_PRECISION)
target_link_libraries(visform_world PRIVATE ${BULLET_LIBRARIES})
# law_config.hpp (RobotLimits) is header-only; link the control library once it exists.
target_include_directories(visform_world PUBLIC ${PROJECT_SOURCE_DIR}/libs/control/include)


# The scenario's markers as libs/markers types: shared by the world's cameras
# and the vision service, so both use the same octagon.
if(TARGET visform::scenario AND TARGET visform::markers)
  add_library(visform_world_markers STATIC app/marker_setup.cpp)
  target_include_directories(visform_world_markers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app)
  target_link_libraries(visform_world_markers PUBLIC visform::scenario visform::markers PRIVATE visform_warnings)
  add_library(visform::world_markers ALIAS visform_world_markers)
endif()

# The world program: needs the scenario, metrics and DDS libraries (and the
# renderer for --measure vision).
if(TARGET visform::scenario AND TARGET visform::metrics AND TARGET visform::dds)
  find_package(CLI11 REQUIRED)
  set(_world_sources app/main.cpp app/world_app.cpp app/scenario_setup.cpp app/camera_stage.cpp app/frame_pipeline.cpp)
  set(_world_deps visform::world visform::scenario visform::metrics visform::dds CLI11::CLI11)
  if(TARGET visform::render AND TARGET visform_world_markers)
    list(APPEND _world_deps visform::render visform::world_markers)
  endif()
  visform_program(visform-world SOURCES ${_world_sources} DEPS ${_world_deps})
  if(TARGET visform::render AND TARGET visform_world_markers)
    target_compile_definitions(visform-world PRIVATE VISFORM_WORLD_HAS_RENDER)
  endif()
endif()
