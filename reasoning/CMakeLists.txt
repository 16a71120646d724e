# FCL and CLP are used only inside these .cpp files (PRIVATE).
cairn_add_library(reasoning SOURCES
  src/polygon2d.cpp
  src/convex_body.cpp
  src/narrow_phase.cpp
  src/contact_detector.cpp
  src/equilibrium_check.cpp
  src/equilibrium_lp.cpp
  src/lp_certificate.cpp
  src/lp_start_guard.cpp
  src/support_analysis.cpp
  src/sample_edge_sets.cpp
  src/standing.cpp
  src/standing_draw.cpp
  src/standing_excuse.cpp
  src/support_graph.cpp
  src/support_graph_io.cpp
  src/removal_plan.cpp
  src/removal_plan_objects.cpp
  src/stability_model.cpp
  src/support_edge_model.cpp
  src/equilibrium_model.cpp
  src/removal_planner.cpp
  PUBLIC cairn::core cairn::perception
  PRIVATE fcl PkgConfig::CLP Threads::Threads
)
