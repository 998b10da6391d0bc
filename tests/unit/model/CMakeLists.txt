visform_test(test_model
  SOURCES test_unicycle.cpp test_polar_first_order.cpp test_second_order.cpp
  DEPS visform::model)
