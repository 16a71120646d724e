# The pipeline: load -> fit -> graph -> plan -> schedule as one API (above planner).
add_library(cairn_pipeline
  src/pipeline_options.cpp
  src/pipeline.cpp
  src/reperception.cpp
)
add_library(cairn::pipeline ALIAS cairn_pipeline)
set_target_properties(cairn_pipeline PROPERTIES EXPORT_NAME pipeline OUTPUT_NAME cairn_pipeline)
target_include_directories(cairn_pipeline PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(cairn_pipeline PUBLIC cairn::core cairn::perception cairn::reasoning
  cairn::planner)
install(TARGETS cairn_pipeline EXPORT cairnTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
