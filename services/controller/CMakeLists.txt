# Robot K's controller service (docs/architecture.md §1): observations + odometry -> cmd_vel.
# controller_core is the pure part (no DDS), unit-tested in tests/unit/world.
add_library(visform_controller_core STATIC controller_core.cpp)
target_include_directories(visform_controller_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visform_controller_core PUBLIC visform::scenario visform::control visform::estimation visform::formation PRIVATE visform_warnings)
add_library(visform::controller_core ALIAS visform_controller_core)
visform_program(visform-controller SOURCES main.cpp controller_app.cpp
                DEPS visform::controller_core visform::dds visform::cli)
