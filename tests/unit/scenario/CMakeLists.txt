visform_test(test_scenario SOURCES test_scenario.cpp test_scenario_fuzz.cpp test_feasibility.cpp
             test_safety_section.cpp test_faults.cpp DEPS visform::scenario)
visform_test(test_scenario_markers SOURCES test_markers.cpp DEPS visform::scenario_markers)
