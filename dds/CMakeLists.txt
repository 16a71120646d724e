# cairn::dds: the DDS edge. Conversions between cairn's types and the generated DDS types
# (cairn::msgs), validation of incoming samples, a thin Fast DDS layer (participant, typed
# writers/readers, QoS profiles), structured logging and the perception / reasoning components
# that apps/cairn-perception, apps/cairn-reasoning and `cairn bringup` run. Fast DDS appears in
# this library's headers and nowhere else in cairn's libraries.

# The default QoS profiles are compiled in (config/cairn_qos.xml; cmake re-runs when it changes).
set(CAIRN_QOS_FILE ${PROJECT_SOURCE_DIR}/config/cairn_qos.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CAIRN_QOS_FILE})
file(READ ${CAIRN_QOS_FILE} CAIRN_QOS_XML)
configure_file(builtin_qos.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_qos.cpp @ONLY)

add_library(cairn_dds
  src/message_limits.cpp
  src/message_header.cpp
  src/cloud_conversion.cpp
  src/scene_conversion.cpp
  src/graph_conversion.cpp
  src/graph_fields.cpp
  src/graph_wire.cpp
  src/encapsulation.cpp
  src/plan_conversion.cpp
  src/dds_settings.cpp
  src/log.cpp
  src/shutdown.cpp
  src/participant.cpp
  src/perception_component.cpp
  src/reasoning_component.cpp
  src/component_config.cpp
  src/schedule_conversion.cpp
  src/planner_component.cpp
  src/endpoint_logging.cpp
  src/upstream_liveliness.cpp
  src/component_worker.cpp
  src/component_participant.cpp
  src/liveliness_assertion.cpp
  src/socket_buffers.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_qos.cpp
)
add_library(cairn::dds ALIAS cairn_dds)
set_target_properties(cairn_dds PROPERTIES EXPORT_NAME dds OUTPUT_NAME cairn_dds)
target_include_directories(cairn_dds PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cairn_dds
  PUBLIC cairn::msgs cairn::core cairn::perception cairn::reasoning nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads)
target_compile_definitions(cairn_dds PUBLIC CAIRN_QOS_FILE="${CAIRN_QOS_FILE}")
# The grasp schedule's conversion and the planner component (cairn-planner).
target_link_libraries(cairn_dds PUBLIC cairn::planner)
