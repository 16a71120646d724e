# FCL and CLP are used only inside these .cpp files (PRIVATE).
add_library(cairn_reasoning
  src/support_ground_truth.cpp
  src/support_metrics.cpp
  src/polygon2d.cpp
  src/convex_body.cpp
  src/narrow_phase.cpp
  src/contact_detector.cpp
  src/equilibrium_check.cpp
  src/lp_certificate.cpp
  src/support_analysis.cpp
  src/sample_edge_sets.cpp
  src/standing.cpp
  src/support_graph.cpp
  src/support_graph_io.cpp
  src/support_mapping.cpp
  src/removal_plan.cpp
  src/stability_model.cpp
  src/support_edge_model.cpp
  src/equilibrium_model.cpp
  src/removal_planner.cpp
)
add_library(cairn::reasoning ALIAS cairn_reasoning)
set_target_properties(cairn_reasoning PROPERTIES EXPORT_NAME reasoning OUTPUT_NAME cairn_reasoning)
target_include_directories(cairn_reasoning PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(cairn_reasoning PUBLIC cairn::core cairn::perception
  PRIVATE fcl PkgConfig::CLP Threads::Threads)
install(TARGETS cairn_reasoning EXPORT cairnTargets)
