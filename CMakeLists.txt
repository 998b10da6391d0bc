cmake_minimum_required(VERSION 3.25)
project(visform VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VISFORM_WERROR "Treat warnings as errors (CI)" OFF)
set(VISFORM_SANITIZE "" CACHE STRING "Sanitizer build: address (ASan+UBSan) or thread")
option(VISFORM_BENCHMARKS "Build benchmark programs" ON)

include(cmake/Visform.cmake)
enable_testing()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)

# Pure libraries, in dependency order (DESIGN §4). A folder that does not exist
# yet is skipped, so the tree builds while pieces are being added.
set(VISFORM_LIBS core model estimation control formation markers render vision scenario dds)
foreach(lib IN LISTS VISFORM_LIBS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/libs/${lib}/CMakeLists.txt)
    add_subdirectory(libs/${lib})
  endif()
endforeach()

foreach(dir IN ITEMS sim/ideal sim/world services/vision services/controller tools/markers tools/detect tools/vision_bench tools/audit)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

foreach(lib IN LISTS VISFORM_LIBS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/unit/${lib}/CMakeLists.txt)
    add_subdirectory(tests/unit/${lib})
  endif()
endforeach()
foreach(dir IN ITEMS tests/integration tests/system)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
