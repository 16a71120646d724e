# cairn::pipeline: load -> fit -> graph -> plan -> schedule as one API (above planner).
cairn_add_library(pipeline SOURCES
  src/pipeline_options.cpp
  src/pipeline.cpp
  src/reperception.cpp
  src/table_reuse.cpp
  PUBLIC cairn::core cairn::perception cairn::reasoning cairn::planner
)
