visform_test(test_dds SOURCES test_access.cpp test_topics.cpp test_time.cpp test_pubsub.cpp test_shutdown_signal.cpp test_profiles.cpp test_tid_cache.cpp test_rtps_room.cpp test_using_namespace.cpp test_receive_over_udp.cpp test_pump.cpp test_service.cpp
  DEPS visform::dds)

# A participant configured as rmw_fastrtps configures one (test_ros2_profile).
add_executable(visform-ros2-listener ros2_listener.cpp)
target_link_libraries(visform-ros2-listener PRIVATE visform::msgs fastrtps visform_warnings)
set_target_properties(visform-ros2-listener PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
visform_test(test_ros2_profile SOURCES test_ros2_profile.cpp DEPS visform::dds)
add_dependencies(test_ros2_profile visform-ros2-listener)
