# Robot K's vision service (docs/architecture.md §1): camera frames -> Observations + pan.
# vision_core is the pure part (no DDS).
add_library(visform_vision_core STATIC vision_core.cpp)
target_include_directories(visform_vision_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visform_vision_core PUBLIC visform::vision visform::scenario_markers PRIVATE visform_warnings)
add_library(visform::vision_core ALIAS visform_vision_core)
visform_program(visform-vision SOURCES main.cpp vision_app.cpp
                DEPS visform::vision_core visform::dds visform::messages visform::cli)
