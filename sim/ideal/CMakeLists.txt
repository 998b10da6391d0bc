find_package(CLI11 REQUIRED)
add_library(visform_ideal_sim STATIC ideal_sim.cpp)
target_include_directories(visform_ideal_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visform_ideal_sim PUBLIC visform::metrics visform::control visform::model
                      PRIVATE visform_warnings)
visform_program(visform-sim SOURCES main.cpp DEPS visform_ideal_sim CLI11::CLI11)
target_compile_definitions(visform-sim PRIVATE VISFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
visform_program(visform-eps-sweep SOURCES eps_sweep.cpp DEPS visform_ideal_sim CLI11::CLI11)
target_compile_definitions(visform-eps-sweep PRIVATE VISFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
