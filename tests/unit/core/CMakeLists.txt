visform_test(test_core SOURCES test_angles.cpp test_se2.cpp test_rng.cpp test_scheduling.cpp test_atomic_file.cpp DEPS visform::core)
