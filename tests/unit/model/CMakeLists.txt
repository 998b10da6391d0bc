visform_test(test_model
  SOURCES test_unicycle.cpp test_polar_first_order.cpp test_second_order.cpp test_dead_reckoning.cpp
  DEPS visform::model)
