cairn_add_library(core SOURCES
  src/primitive.cpp
  src/primitive_extent.cpp
  src/table.cpp
  src/scene.cpp
  src/json.cpp
  src/process_memory.cpp
  src/limits.cpp
  src/json_read.cpp
  src/output_file.cpp
  src/parallel_for.cpp
  src/validation.cpp
  src/precondition.cpp
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads
)
