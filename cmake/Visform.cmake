# Project-wide compile settings and helpers for libraries, programs and tests.
include(GoogleTest)

add_library(visform_warnings INTERFACE)
target_compile_options(visform_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(VISFORM_WERROR)
  target_compile_options(visform_warnings INTERFACE -Werror)
endif()

if(VISFORM_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(VISFORM_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT VISFORM_SANITIZE STREQUAL "")
  message(FATAL_ERROR "VISFORM_SANITIZE must be empty, 'address' or 'thread', not '${VISFORM_SANITIZE}'")
endif()

# visform_library(<name> SOURCES ... [DEPS ...])
# Defines target visform_<name> (alias visform::<name>) with public headers in
# libs/<name>/include/visform/<name>/.
function(visform_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(ARG_SOURCES)
    add_library(visform_${name} STATIC ${ARG_SOURCES})
    target_include_directories(visform_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(visform_${name} PUBLIC ${ARG_DEPS} PRIVATE visform_warnings)
    set_target_properties(visform_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  else()
    add_library(visform_${name} INTERFACE)
    target_include_directories(visform_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(visform_${name} INTERFACE ${ARG_DEPS})
  endif()
  add_library(visform::${name} ALIAS visform_${name})
endfunction()

# visform_program(<name> SOURCES ... [DEPS ...]) — an executable in build/bin.
function(visform_program name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} visform_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  set_property(GLOBAL APPEND PROPERTY VISFORM_PROGRAMS ${name})
endfunction()

# visform_test(<name> SOURCES ... [DEPS ...] [LABELS ...]) — a GoogleTest binary
# whose tests ctest discovers one by one.
function(visform_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main GTest::gmock visform_warnings)
  target_compile_definitions(${name} PRIVATE VISFORM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             VISFORM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT 600)
endfunction()
