# cairn::recording: the recording file format of `cairn record` / `cairn replay`, the recorder and
# replayer (Fast DDS, pass-through types) and the extraction of a plan check's inputs from a
# recording (the grasp schedule's DDS conversion is in cairn::dds). Part of the DDS edge (links
# cairn::dds, and cairn::components for its log lines).
cairn_add_library(recording SOURCES
  src/recording_file.cpp
  src/recorded_inputs.cpp
  src/recorder.cpp
  PUBLIC cairn::dds cairn::components cairn::planner nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads
)
