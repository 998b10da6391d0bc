find_package(CLI11 REQUIRED)
visform_program(visform-scenario-info SOURCES main.cpp DEPS visform::scenario visform::scenario_markers nlohmann_json::nlohmann_json CLI11::CLI11)
