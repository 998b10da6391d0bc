# visform-permissions: DDS Security governance and permissions documents (docs/security.md).
visform_program(visform-permissions SOURCES main.cpp DEPS visform::dds visform::cli)
