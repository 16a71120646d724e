# cairn::dds: the DDS edge. Conversions between cairn's types and the generated DDS types
# (cairn::msgs), validation of incoming samples and a thin Fast DDS layer (participant, typed
# writers/readers, QoS profiles). The components that use it are in components/. Fast DDS
# appears in this library's headers and nowhere else in cairn's libraries.

# The default QoS profiles (config/cairn_qos.xml) are compiled in (cmake re-runs when the file
# changes) and installed to share/cairn/, where programs look first (src/qos_file.cpp).
set(_qos_file ${PROJECT_SOURCE_DIR}/config/cairn_qos.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_qos_file})
file(READ ${_qos_file} CAIRN_QOS_XML)
configure_file(builtin_qos.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_qos.cpp @ONLY)
install(FILES ${_qos_file} DESTINATION ${CMAKE_INSTALL_DATADIR}/cairn COMPONENT runtime)

cairn_add_library(dds SOURCES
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
  src/participant.cpp
  src/qos_file.cpp
  src/schedule_conversion.cpp
  src/liveliness_assertion.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_qos.cpp
  PUBLIC cairn::msgs cairn::core cairn::perception cairn::reasoning nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads
)
# The grasp schedule's conversion.
target_link_libraries(cairn_dds PUBLIC cairn::planner)

# Live markers for RViz 2 / Foxglove (visualization_msgs/MarkerArray).
target_sources(cairn_dds PRIVATE src/marker_options.cpp src/marker_conversion.cpp)
