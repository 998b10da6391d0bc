# Thin Fast DDS layer (docs/architecture.md §4): participants scoped per robot, QoS presets,
# typed pub/sub, shutdown signal. The message types come from idl/.
add_subdirectory(${PROJECT_SOURCE_DIR}/idl ${CMAKE_BINARY_DIR}/idl)

visform_library(dds
  SOURCES src/access.cpp src/permissions.cpp src/domain.cpp src/endpoints.cpp src/isolation.cpp src/odometry.cpp src/participant.cpp src/participant_core.cpp src/pump.cpp src/qos.cpp src/rtps_room.cpp src/service.cpp
          src/shutdown_signal.cpp src/tid_cache.cpp src/time.cpp src/topics.cpp
  DEPS visform::core visform::msgs fastrtps fastcdr ${CMAKE_DL_LIBS})
