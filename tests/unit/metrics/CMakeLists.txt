visform_test(test_metrics SOURCES test_summary.cpp test_run_folder.cpp DEPS visform::metrics)
