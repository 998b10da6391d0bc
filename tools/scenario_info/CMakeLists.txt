visform_program(visform-scenario-info SOURCES main.cpp DEPS visform::scenario visform::scenario_markers nlohmann_json::nlohmann_json visform::cli)
