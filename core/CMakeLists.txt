add_library(cairn_core
  src/primitive.cpp
  src/table.cpp
  src/scene.cpp
  src/json.cpp
  src/process_memory.cpp
  src/limits.cpp
  src/json_read.cpp
  src/output_file.cpp
)
add_library(cairn::core ALIAS cairn_core)
set_target_properties(cairn_core PROPERTIES EXPORT_NAME core OUTPUT_NAME cairn_core)
target_include_directories(cairn_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(cairn_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
install(TARGETS cairn_core EXPORT cairnTargets)
