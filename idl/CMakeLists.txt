# cairn::msgs: the DDS types of cairn and the ROS 2 types it speaks, generated at build time by
# fastddsgen -typeros2 (type names pkg::msg::dds_::Name_) from idl/dds/<pkg>/msg/<Name>.idl into
# ${CMAKE_BINARY_DIR}/idl/<pkg>/msg/. The generated code is never committed. Only the DDS edge
# (dds/, apps/, tests/dds, bench) links this target; the libraries do not.
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(CAIRN_IDL_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/dds)
set(CAIRN_IDL_OUT ${CMAKE_BINARY_DIR}/idl)
set(CAIRN_IDL_FILES
  builtin_interfaces/msg/Time.idl
  std_msgs/msg/Header.idl
  geometry_msgs/msg/Point.idl
  geometry_msgs/msg/Vector3.idl
  geometry_msgs/msg/Quaternion.idl
  geometry_msgs/msg/Pose.idl
  sensor_msgs/msg/PointField.idl
  sensor_msgs/msg/PointCloud2.idl
  cairn_msgs/msg/Header.idl
  cairn_msgs/msg/Primitive.idl
  cairn_msgs/msg/TypeGaussian.idl
  cairn_msgs/msg/ObjectDistribution.idl
  cairn_msgs/msg/Table.idl
  cairn_msgs/msg/SupportEdge.idl
  cairn_msgs/msg/SupportGraph.idl
  cairn_msgs/msg/TaskRequest.idl
  cairn_msgs/msg/RemovalStep.idl
  cairn_msgs/msg/RemovalPlan.idl
  cairn_msgs/msg/GraspAction.idl
  cairn_msgs/msg/GraspSchedule.idl
  builtin_interfaces/msg/Duration.idl
  std_msgs/msg/ColorRGBA.idl
  sensor_msgs/msg/CompressedImage.idl
  visualization_msgs/msg/UVCoordinate.idl
  visualization_msgs/msg/MeshFile.idl
  visualization_msgs/msg/Marker.idl
  visualization_msgs/msg/MarkerArray.idl
)

set(all_idl)
foreach(idl ${CAIRN_IDL_FILES})
  list(APPEND all_idl ${CAIRN_IDL_ROOT}/${idl})
endforeach()

set(generated_sources)
set(generated_outputs)
foreach(idl ${CAIRN_IDL_FILES})
  get_filename_component(name ${idl} NAME_WE)
  get_filename_component(dir ${idl} DIRECTORY)
  set(base ${CAIRN_IDL_OUT}/${dir}/${name})
  list(APPEND generated_outputs ${base}.h ${base}.cxx ${base}PubSubTypes.h ${base}PubSubTypes.cxx)
  list(APPEND generated_sources ${base}.cxx ${base}PubSubTypes.cxx)
endforeach()
# One command generates every IDL, serially (see run_fastddsgen.cmake). Every output depends on
# all IDLs: includes change rarely and regeneration takes seconds.
string(REPLACE ";" "," idl_list "${CAIRN_IDL_FILES}")
add_custom_command(
  OUTPUT ${generated_outputs}
  COMMAND ${CMAKE_COMMAND} -DFASTDDSGEN=${FASTDDSGEN_EXECUTABLE} -DIDL_ROOT=${CAIRN_IDL_ROOT}
          "-DIDLS=${idl_list}" -DOUT_ROOT=${CAIRN_IDL_OUT} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fastddsgen.cmake
  DEPENDS ${all_idl} ${CMAKE_CURRENT_SOURCE_DIR}/run_fastddsgen.cmake
  COMMENT "fastddsgen: the IDL files of idl/dds"
  VERBATIM)

cairn_add_library(msgs SOURCES
  ${generated_sources}
  PUBLIC fastcdr fastrtps
)
# The generated headers are installed to include/cairn/idl/ (not include/: they hold ROS 2
# package folders such as std_msgs/ that a ROS 2 install has too).
target_include_directories(cairn_msgs SYSTEM PUBLIC $<BUILD_INTERFACE:${CAIRN_IDL_OUT}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/cairn/idl>)
install(DIRECTORY ${CAIRN_IDL_OUT}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cairn/idl
  COMPONENT development FILES_MATCHING PATTERN "*.h")
# Generated code is not ours to keep warning-free.
target_compile_options(cairn_msgs PRIVATE -w)
