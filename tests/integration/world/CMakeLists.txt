# Integration tests of sim/world and the robot services as real processes.
# Included from tests/integration/CMakeLists.txt (visform_integration_test).
visform_integration_test(world_oracle oracle_test.py DOMAIN 85 TIMEOUT 300)
visform_integration_test(world_vision vision_test.py DOMAIN 86 TIMEOUT 600)
visform_integration_test(world_latency latency_test.py DOMAIN 72 TIMEOUT 600)
# world_oracle's second run is under SCHED_FIFO (core/scheduling.hpp), which
# leaves a test beside it ~5 % of the CPU: run it alone.
set_tests_properties(world_oracle PROPERTIES RUN_SERIAL TRUE)
