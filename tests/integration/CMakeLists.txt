# Integration tests: real processes talking DDS on this machine.
# One add_test per test file; each test gets its own DDS domain
# (VISFORM_DOMAIN) so `ctest -j2` can run them side by side. To add one:
#   visform_integration_test(<name> <script-or-binary> DOMAIN <unique id> [ARGS ...])
# DOMAIN: 60-89, different for every test (SHARED_DOMAIN: tests that run one
# after another under a RESOURCE_LOCK); a base taken twice is a configure
# error. The run adds 30 * (pid % 3) (domain_spread.py), so a spread domain
# never meets another test's: keep both in step. Unit tests use 170-229.
find_package(CLI11 REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_executable(visform-dds-probe dds_probe.cpp)
target_link_libraries(visform-dds-probe PRIVATE visform::dds CLI11::CLI11 visform_warnings)
set_target_properties(visform-dds-probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

function(visform_integration_test name script)
  cmake_parse_arguments(ARG "SHARED_DOMAIN" "DOMAIN;TIMEOUT" "ARGS;DEPENDS_ON" ${ARGN})
  if(NOT ARG_DOMAIN)
    message(FATAL_ERROR "visform_integration_test(${name}): DOMAIN is required")
  endif()
  if(ARG_DOMAIN LESS 60 OR ARG_DOMAIN GREATER 89)
    message(FATAL_ERROR "visform_integration_test(${name}): DOMAIN ${ARG_DOMAIN} outside 60-89 (domain_spread.py)")
  endif()
  # Two tests in one domain under ctest -j2 see each other's swarm (the same
  # topics and partitions): each fails in its own way.
  get_property(taken GLOBAL PROPERTY VISFORM_INTEGRATION_DOMAIN_${ARG_DOMAIN})
  if(taken AND NOT ARG_SHARED_DOMAIN)
    message(FATAL_ERROR "visform_integration_test(${name}): DOMAIN ${ARG_DOMAIN} is ${taken}'s")
  endif()
  if(NOT taken)
    set_property(GLOBAL PROPERTY VISFORM_INTEGRATION_DOMAIN_${ARG_DOMAIN} ${name})
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  if(script MATCHES "\\.py$")
    set(cmd ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${script})
  else()
    set(cmd ${script})
  endif()
  add_test(NAME ${name} COMMAND ${cmd} ${ARG_ARGS})
  # Exit code 77 = skipped (a program it needs is not built, no root for
  # network namespaces); under CI=true the tests return 1 instead
  # (swarm_helpers.skip), so a CI machine cannot pass by skipping.
  set_tests_properties(${name} PROPERTIES
    LABELS integration TIMEOUT ${ARG_TIMEOUT} SKIP_RETURN_CODE 77
    ENVIRONMENT "VISFORM_DOMAIN=${ARG_DOMAIN};VISFORM_SOURCE_DIR=${PROJECT_SOURCE_DIR};VISFORM_BINARY_DIR=${PROJECT_BINARY_DIR}")
endfunction()

visform_integration_test(dds_audit dds_audit_test.py DOMAIN 61 TIMEOUT 60)
visform_integration_test(dds_lease dds_lease_test.py DOMAIN 64 TIMEOUT 60)
visform_integration_test(dds_netns dds_netns_test.py DOMAIN 65 TIMEOUT 120)
visform_integration_test(swarm_standin swarm_standin_test.py DOMAIN 62 TIMEOUT 300)
visform_integration_test(swarm_real swarm_real_test.py DOMAIN 63 TIMEOUT 600)
visform_integration_test(swarm_seven_vision swarm_seven_vision_test.py DOMAIN 66 TIMEOUT 420)
visform_integration_test(swarm_kill_vision swarm_kill_vision_test.py DOMAIN 67 TIMEOUT 300)
visform_integration_test(swarm_thesis_vision swarm_thesis_vision_test.py DOMAIN 68 TIMEOUT 240)
visform_integration_test(swarm_deep_vision swarm_deep_vision_test.py DOMAIN 69 TIMEOUT 420)
# Secure mode (docs/security.md): the rogue participant and the five security
# tests share DOMAIN 73 and run one after another (RESOURCE_LOCK), so that no
# test's rogue meets another test's swarm.
add_executable(visform-rogue security/rogue.cpp)
target_link_libraries(visform-rogue PRIVATE visform::dds visform::msgs CLI11::CLI11 nlohmann_json::nlohmann_json
                      visform_warnings)
set_target_properties(visform-rogue PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_executable(visform-room-probe security/room_probe.cpp)
target_link_libraries(visform-room-probe PRIVATE visform::dds visform::msgs visform::cli nlohmann_json::nlohmann_json
                      visform_warnings)
set_target_properties(visform-room-probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
foreach(t keys no_credentials identity bad_credentials capture lockstep)
  visform_integration_test(security_${t} security/${t}_test.py DOMAIN 73 SHARED_DOMAIN TIMEOUT 180)
  set_tests_properties(security_${t} PROPERTIES LABELS "integration;security" RESOURCE_LOCK visform_security)
endforeach()
# Frames of every size around one fragment from a secure writer (the RTPS
# protection room of libs/dds/src/rtps_room.cpp): its own domain.
visform_integration_test(security_room security/room_test.py DOMAIN 83 TIMEOUT 180)
set_tests_properties(security_room PROPERTIES LABELS "integration;security")
# Secure mode on the namespace testbed (--secure --netns): its own domain and lab.
visform_integration_test(security_netns security/netns_test.py DOMAIN 77 TIMEOUT 300)
set_tests_properties(security_netns PROPERTIES LABELS "integration;security;multihost")
# Namespace hosts on a bridge (deploy/netlab): `ctest -L multihost`, < 3 minutes.
visform_integration_test(swarm_multihost swarm_multihost_test.py DOMAIN 76 TIMEOUT 180)
set_tests_properties(swarm_multihost PROPERTIES LABELS "integration;multihost")
# No DDS (domain unused): hosts files, placement, generated profiles.
visform_integration_test(swarm_hosts_file swarm_hosts_file_test.py DOMAIN 84 TIMEOUT 120)
set_tests_properties(swarm_hosts_file PROPERTIES LABELS "integration;multihost")
# Link faults on the namespace testbed (2 % loss, delay, partitions): < 2 minutes.
visform_integration_test(swarm_netfaults swarm_netfaults_test.py DOMAIN 79 TIMEOUT 240)
set_tests_properties(swarm_netfaults PROPERTIES LABELS "integration;multihost;faults")
visform_integration_test(swarm_safety swarm_safety_test.py DOMAIN 75 TIMEOUT 900)
set_tests_properties(swarm_safety PROPERTIES LABELS "integration;safety")
# The filter against a fast chain's killed leader, a robot paused beside a
# path (each also with the filter off: it collides) and crossing formations.
visform_integration_test(safety_faults safety_faults_test.py DOMAIN 80 TIMEOUT 900)
set_tests_properties(safety_faults PROPERTIES LABELS "integration;safety")
# scripts/contacts on a made-up run folder (no DDS): each episode's cause.
visform_integration_test(contacts contacts_test.py DOMAIN 81 TIMEOUT 60)
set_tests_properties(contacts PROPERTIES LABELS "integration;safety")
# No DDS: the scripts' command lines (--help changes nothing, bad arguments exit 2).
visform_integration_test(scripts_cli scripts_cli_test.py DOMAIN 74 TIMEOUT 120)

# Tests of sim/world and the services (written by the world team), same helper.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/world/CMakeLists.txt)
  add_subdirectory(world)
endif()
# Fault campaigns (README "Fault experiments"): ctest -L faults, under 3 minutes.
visform_integration_test(swarm_faults_demo swarm_faults_demo_test.py DOMAIN 60 TIMEOUT 400)
visform_integration_test(swarm_faults_seven swarm_faults_seven_test.py DOMAIN 70 TIMEOUT 300)
visform_integration_test(swarm_faults_chaos swarm_faults_chaos_test.py DOMAIN 71 TIMEOUT 300)
# The world and the launcher killed; the seven-robot fallback with vision in the loop.
visform_integration_test(swarm_faults_world swarm_faults_world_test.py DOMAIN 78 TIMEOUT 300)
# A two-leader follower's leader killed under vision: it falls back (Remark 5.1.5).
visform_integration_test(swarm_faults_fallback swarm_faults_fallback_test.py DOMAIN 82 TIMEOUT 300)
# Paused past the command timeout: declared dead, revived by its services' answers.
visform_integration_test(swarm_faults_pause swarm_faults_pause_test.py DOMAIN 87 TIMEOUT 300)
set_tests_properties(swarm_faults_demo swarm_faults_seven swarm_faults_chaos swarm_faults_world
                     swarm_faults_fallback swarm_faults_pause PROPERTIES LABELS "integration;faults")
