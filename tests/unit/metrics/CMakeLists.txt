visform_test(test_metrics SOURCES test_summary.cpp DEPS visform::metrics)
