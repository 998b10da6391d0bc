visform_test(test_cli SOURCES test_program.cpp DEPS visform::cli)
