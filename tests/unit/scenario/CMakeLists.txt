visform_test(test_scenario SOURCES test_scenario.cpp DEPS visform::scenario)
