# cairn::recording: the recording file format of `cairn record` / `cairn replay`, the recorder and
# replayer (Fast DDS, pass-through types) and the extraction of a plan check's inputs from a
# recording (the grasp schedule's DDS conversion is in cairn::dds). Part of the DDS edge (links
# cairn::dds, and cairn::components for its log lines).
# The .msg texts of MCAP recordings' ros2msg schemas, compiled in.
file(GLOB CAIRN_MSG_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/cairn_msgs/msg/*.msg
     ${CMAKE_CURRENT_SOURCE_DIR}/ros2msg/*/msg/*.msg)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/ros2msg_table.cpp
  COMMAND ${CMAKE_COMMAND} "-DMSG_FILES=${CAIRN_MSG_FILES}"
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/ros2msg_table.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/ros2msg_table.cmake
  DEPENDS ${CAIRN_MSG_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/ros2msg_table.cmake
  COMMENT "ros2msg schemas of MCAP recordings"
  VERBATIM)
cairn_add_library(recording SOURCES
  src/recording_file.cpp
  src/recorded_inputs.cpp
  src/recorder.cpp
  src/mcap_file.cpp
  src/ros2msg_schemas.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/ros2msg_table.cpp
  PUBLIC cairn::dds cairn::components cairn::planner nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads
)
