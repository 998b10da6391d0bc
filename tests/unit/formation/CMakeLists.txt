visform_test(test_formation SOURCES test_graph.cpp test_shape.cpp DEPS visform::formation)
