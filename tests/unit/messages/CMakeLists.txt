visform_test(test_messages SOURCES test_observation.cpp DEPS visform::messages)
