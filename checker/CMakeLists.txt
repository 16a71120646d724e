# cairn::checker: the offline plan checker (re-checks a grasp schedule against its scene: dense
# FCL path checks, Monte Carlo removal risk, Bullet removal simulation). FCL is used only inside
# these .cpp files; Bullet through synthetic::PhysicsWorld.
cairn_add_library(checker SOURCES
  src/plan_check_options.cpp
  src/schedule_steps.cpp
  src/schedule_plan_match.cpp
  src/path_collision_check.cpp
  src/schedule_risk.cpp
  src/removal_simulation.cpp
  src/plan_check_report.cpp
  src/plan_checker.cpp
  PUBLIC cairn::core cairn::perception cairn::reasoning cairn::planner cairn::synthetic
  PRIVATE fcl
)
