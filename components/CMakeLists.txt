# cairn::components: the perception, reasoning and planner components that apps/cairn-perception,
# apps/cairn-reasoning, apps/cairn-planner and `cairn bringup` run, their JSON config, structured
# logging, endpoint and upstream liveliness logging, workers and shutdown on signals. Built on
# cairn::dds (types, conversions, participants, QoS).
cairn_add_library(components SOURCES
  src/log.cpp
  src/shutdown.cpp
  src/perception_component.cpp
  src/reasoning_component.cpp
  src/component_config.cpp
  src/planner_component.cpp
  src/endpoint_logging.cpp
  src/upstream_liveliness.cpp
  src/component_worker.cpp
  src/component_participant.cpp
  src/marker_writer.cpp
  src/socket_buffers.cpp
  PUBLIC cairn::dds cairn::core cairn::perception cairn::reasoning cairn::planner
    nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads
)
