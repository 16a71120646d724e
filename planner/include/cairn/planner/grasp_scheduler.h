#pragma once
/// @file
/// The grasp scheduler: turns a removal plan into a grasp schedule for the two hands
/// (cairn/planner/grasp_schedule.h describes the actions and the failure reasons).
///
/// Per removal step (objects taken off in earlier steps are gone from the collision scene; a
/// hand that braces or is home is an obstacle to the other):
/// 1. Hand assignment. A hand still bracing an object that this step keeps braced stays; a hand
///    bracing the object this step removes is the picking hand. Otherwise each free assignment is
///    tried (one hand picks; the other braces when the step has a brace): every hand whose
///    workspace holds some candidate. The assignment with the least total path length of its
///    actions wins; ties go to the left hand picking.
/// 2. Brace first. For the bracing hand, brace candidates (each turned to its roll nearest the
///    hand's orientation, GraspCandidate::nearestRoll) in order of the straight-line distance
///    from the hand's pose to the pre-brace pose plus 2 x GraspCandidate::raise (grasps near the
///    middle of the object first); the first one whose brace and pre-brace poses
///    are valid, whose straight approach is valid and to whose pre-brace pose OMPL finds a path
///    is taken. The brace hand is then placed as an obstacle at its brace pose.
/// 3. Pick. Grasp candidates likewise ordered; a candidate is taken when the grasp and pre-grasp
///    poses are valid (the object as the query's target), the straight approach is valid, the
///    straight lift (object carried) is valid, OMPL finds a path to the pre-grasp pose and
///    (carrying the object) from the lifted pose back home. At most `max_planned_candidates` per
///    hand reach OMPL.
/// 4. The object is taken out of the collision scene; braces the next step does not keep are
///    released (straight back to the pre-brace pose, then home with OMPL).
///
/// Seeds: OMPL query i of the schedule (in the order above) uses splitSeed(seed, i), so the same
/// inputs and seed give the same schedule (see the determinism note in
/// cairn/planner/motion_planner.h).

#include <cstdint>
#include <string>

#include "cairn/planner/grasp_candidate.h"
#include "cairn/planner/grasp_schedule.h"
#include "cairn/planner/hand_model.h"
#include "cairn/planner/motion_planner.h"
#include "cairn/planner/planning_scene.h"
#include "cairn/reasoning/removal_plan.h"

namespace cairn::planner {

/// Options of scheduleGrasps.
struct GraspSchedulerOptions {
  HandModelOptions hands;  ///< the robot
  GraspCandidateOptions candidates;
  MotionPlannerOptions motion;
  double carried_shrink = 0.008;   ///< m, CarriedObject::shrink of lifted objects, >= 0
  double lift_height = 0.10;       ///< m, > 0, straight up from the grasp pose
  int max_planned_candidates = 6;  ///< per hand and action, >= 1
  std::uint64_t seed = 1;          ///< planning seed

  /// True when every part is valid; otherwise false with the reason in *why (if not null).
  bool isValid(std::string* why) const;
};

/// Counters of one scheduleGrasps call.
struct GraspSchedulerStats {
  long ompl_queries = 0;           ///< motion planner queries (MotionPlanner::plan calls)
  long candidates_considered = 0;  ///< grasp and brace candidates examined
  long candidates_rejected_workspace = 0;
  long candidates_rejected_collision = 0;
  long ompl_failures = 0;  ///< queries without a path
  long direct_paths = 0;   ///< queries answered by a valid straight motion (no OMPL)
};

/// Schedules `plan` on `scene` (see the file comment).
/// @throws InputError when the options are invalid, the scene is unusable, the plan has no steps,
///         the plan was made for other objects than the scene's (its `objects` differ, or a step
///         names an object the scene does not have: a plan of another scene), a step removes an
///         object twice or braces the object it removes, or a step braces more than one object
///         (the robot has two hands).
GraspSchedule scheduleGrasps(const PlanningScene& scene, const reasoning::RemovalPlan& plan,
                             const GraspSchedulerOptions& options = {},
                             GraspSchedulerStats* stats = nullptr);

}  // namespace cairn::planner
