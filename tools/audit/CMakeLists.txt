# visform-audit: isolation audit from DDS discovery data (docs/architecture.md §1).
find_package(CLI11 REQUIRED)
visform_program(visform-audit
  SOURCES audit_main.cpp discovery_monitor.cpp
  DEPS visform::dds nlohmann_json::nlohmann_json CLI11::CLI11)

