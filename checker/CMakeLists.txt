# cairn::checker: the offline plan checker (re-checks a grasp schedule against its scene: dense
# FCL path checks, Monte Carlo removal risk, Bullet removal simulation). FCL is used only inside
# these .cpp files; Bullet through synthetic::PhysicsWorld.
add_library(cairn_checker
  src/plan_check_options.cpp
  src/schedule_steps.cpp
  src/schedule_plan_match.cpp
  src/path_collision_check.cpp
  src/schedule_risk.cpp
  src/removal_simulation.cpp
  src/plan_check_report.cpp
  src/plan_checker.cpp
)
add_library(cairn::checker ALIAS cairn_checker)
set_target_properties(cairn_checker PROPERTIES EXPORT_NAME checker OUTPUT_NAME cairn_checker)
target_include_directories(cairn_checker PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(cairn_checker
  PUBLIC cairn::core cairn::perception cairn::reasoning cairn::planner cairn::synthetic
  PRIVATE fcl)
install(TARGETS cairn_checker EXPORT cairnTargets)
