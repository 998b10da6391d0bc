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
  DEPS visform::core nlohmann_json::nlohmann_json)
target_include_directories(visform_world SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_compile_definitions(visform_world PRIVATE BT_USE_DOUBLE_PRECISION)
target_link_libraries(visform_world PRIVATE ${BULLET_LIBRARIES})
# law_config.hpp (RobotLimits) is header-only; link the control library once it exists.
target_include_directories(visform_world PUBLIC ${PROJECT_SOURCE_DIR}/libs/control/include)

# Unit tests: the top-level list adds tests/unit/<lib> only for libs; until
# `world` is added there, bring them in from here (the file guards itself).
if(NOT "world" IN_LIST VISFORM_LIBS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/unit/world ${CMAKE_CURRENT_BINARY_DIR}/unit_tests)
endif()
