# Message types (docs/architecture.md §2): ROS 2 standard messages with ROS 2's DDS names
# (module dds_, trailing _) and the project's visform::msg types.
# fastddsgen runs at build time into the build tree; generated code is never
# committed. Included from libs/dds/CMakeLists.txt; target visform::msgs.
# Headers: #include <sensor_msgs/msg/ImagePubSubTypes.h> etc.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(VISFORM_IDL_FILES
  builtin_interfaces/msg/Time.idl
  std_msgs/msg/Header.idl
  geometry_msgs/msg/Vector3.idl
  geometry_msgs/msg/Twist.idl
  geometry_msgs/msg/TwistStamped.idl
  geometry_msgs/msg/Point.idl
  geometry_msgs/msg/Quaternion.idl
  geometry_msgs/msg/Pose.idl
  geometry_msgs/msg/PoseWithCovariance.idl
  geometry_msgs/msg/TwistWithCovariance.idl
  nav_msgs/msg/Odometry.idl
  sensor_msgs/msg/RegionOfInterest.idl
  sensor_msgs/msg/Image.idl
  sensor_msgs/msg/CameraInfo.idl
  rosgraph_msgs/msg/Clock.idl
  visform/msg/Observations.idl
  visform/msg/GroundTruth.idl
  visform/msg/ServiceStatus.idl
  visform/msg/Pan.idl)

set(gen_root ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(all_idl "")
foreach(idl IN LISTS VISFORM_IDL_FILES)
  list(APPEND all_idl ${CMAKE_CURRENT_SOURCE_DIR}/${idl})
endforeach()

set(gen_sources "")
foreach(idl IN LISTS VISFORM_IDL_FILES)
  get_filename_component(dir ${idl} DIRECTORY)
  get_filename_component(name ${idl} NAME_WE)
  set(out ${gen_root}/${dir})
  set(files ${out}/${name}.cxx ${out}/${name}.h ${out}/${name}PubSubTypes.cxx ${out}/${name}PubSubTypes.h)
  # fastddsgen also writes the included IDLs' code next to each file; only
  # this file's own outputs are compiled, the includes resolve through gen_root.
  add_custom_command(
    OUTPUT ${files}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out} ${out}/.tmp_${name}
    COMMAND ${FASTDDSGEN} -replace -I ${CMAKE_CURRENT_SOURCE_DIR} -d ${out} -t ${out}/.tmp_${name}
            ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
    DEPENDS ${all_idl}
    COMMENT "fastddsgen ${idl}"
    VERBATIM)
  list(APPEND gen_sources ${out}/${name}.cxx ${out}/${name}PubSubTypes.cxx)
endforeach()

add_library(visform_msgs STATIC ${gen_sources})
# Generated code is not ours: no visform_warnings, and -w so it never fails -Werror.
target_compile_options(visform_msgs PRIVATE -w)
target_include_directories(visform_msgs SYSTEM PUBLIC ${gen_root})
target_link_libraries(visform_msgs PUBLIC fastrtps fastcdr)
set_target_properties(visform_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(visform::msgs ALIAS visform_msgs)
