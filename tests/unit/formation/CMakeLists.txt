visform_test(test_formation SOURCES test_graph.cpp DEPS visform::formation)
