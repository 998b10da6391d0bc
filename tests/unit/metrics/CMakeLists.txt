visform_test(test_metrics SOURCES test_summary.cpp test_run_folder.cpp test_band.cpp test_string_report.cpp
  DEPS visform::metrics)
