# The grasp planner. FCL and OMPL are used only inside these .cpp files (PRIVATE).
cairn_add_library(planner SOURCES
  src/hand_model.cpp
  src/pose_path.cpp
  src/planning_scene.cpp
  src/grasp_candidate.cpp
  src/collision_scene.cpp
  src/motion_planner.cpp
  src/grasp_schedule.cpp
  src/schedule_context.cpp
  src/pick_planner.cpp
  src/brace_planner.cpp
  src/grasp_scheduler.cpp
  PUBLIC cairn::core cairn::perception cairn::reasoning
  PRIVATE fcl cairn_ompl
)
