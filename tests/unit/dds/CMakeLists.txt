visform_test(test_dds SOURCES test_topics.cpp test_time.cpp test_pubsub.cpp test_shutdown_signal.cpp test_profiles.cpp test_tid_cache.cpp test_using_namespace.cpp test_receive_over_udp.cpp test_pump.cpp
  DEPS visform::dds)
