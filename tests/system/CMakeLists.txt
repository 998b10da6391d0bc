# System tests: whole programs run as a user would, asserting on their outputs.
if(TARGET visform-sim)
  visform_test(test_sim_cli SOURCES test_sim_cli.cpp run_program.cpp DEPS nlohmann_json::nlohmann_json LABELS system)
  add_dependencies(test_sim_cli visform-sim)
  visform_test(test_thesis_scenarios SOURCES test_thesis_scenarios.cpp run_program.cpp
               DEPS nlohmann_json::nlohmann_json LABELS system)
  add_dependencies(test_thesis_scenarios visform-sim)
  visform_test(test_string_stability SOURCES test_string_stability.cpp run_program.cpp
               DEPS nlohmann_json::nlohmann_json LABELS system)
  add_dependencies(test_string_stability visform-sim visform-scenario-info visform-string-report)
endif()
if(TARGET visform-scenario-info)
  visform_test(test_feasibility_cli SOURCES test_feasibility_cli.cpp run_program.cpp
               DEPS nlohmann_json::nlohmann_json LABELS system)
  add_dependencies(test_feasibility_cli visform-scenario-info)
endif()
if(TARGET visform_ideal_sim)
  visform_test(test_hgo_sampling SOURCES test_hgo_sampling.cpp DEPS visform_ideal_sim LABELS system)
endif()

# Every program's bad command lines and --help (the list of programs from visform_program).
get_property(_programs GLOBAL PROPERTY VISFORM_PROGRAMS)
visform_test(test_command_lines SOURCES test_command_lines.cpp run_program.cpp
             DEPS nlohmann_json::nlohmann_json LABELS system)
add_dependencies(test_command_lines ${_programs})
list(JOIN _programs "," _programs_joined)
target_compile_definitions(test_command_lines PRIVATE VISFORM_PROGRAMS="${_programs_joined}")
