# visform-audit: isolation audit from DDS discovery data (docs/architecture.md §1).
visform_program(visform-audit
  SOURCES audit_main.cpp discovery_monitor.cpp
  DEPS visform::dds nlohmann_json::nlohmann_json visform::cli)

