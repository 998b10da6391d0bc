visform_test(test_cli SOURCES test_program.cpp test_robot_service.cpp DEPS visform::cli)
