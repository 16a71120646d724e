#pragma once
/// @file
/// A grasp schedule: what the two hands do, in order, to carry out a removal plan
/// (cairn/reasoning/removal_plan.h). Produced by scheduleGrasps (cairn/planner/grasp_scheduler.h).
/// Plain values; versioned JSON form "cairn-grasp-schedule/1" (below).
///
/// ## Actions
/// Per removal step, in execution order:
/// - `brace` (if the step braces an object no hand holds yet): the bracing hand moves from where
///   it is to the pre-brace pose and straight onto the brace pose, and stays;
/// - `grasp`: the picking hand moves to the pre-grasp pose and straight in to the grasp pose (if
///   it was bracing this very object, it first backs off straight to its pre-brace pose);
/// - `lift`: it lifts the object straight up by the lift height and carries it back to its home
///   pose (the retreat);
/// - `release` (for each brace the next step no longer needs, and after the last step for every
///   brace not in the plan's held_at_end): the bracing hand backs off straight to its pre-brace
///   pose and returns home.
/// Each action's `path` is a list of TCP waypoints X_CH (frame C) joined by straight motions
/// (cairn/planner/pose_path.h); it starts where the hand is and ends at the action's end pose.
/// `pose` is the hand's pose at the object: the grasp or brace pose (for lift: the grasp pose it
/// lifts from; for release: the brace pose it leaves).
///
/// ## Failures
/// When a step cannot be planned, the schedule holds the actions of the steps before it and one
/// action with `planned` false for the part that failed (its kind is what was attempted, its
/// `failure` and `reason` say why: kUnreachable — no candidate pose lies in a free hand's
/// workspace; kNoCollisionFreeGrasp — every reachable candidate collides at the grasp, pre-grasp,
/// approach or lift; kTimeBudget — candidates were collision-free but no path was found within the
/// planning budget). Later steps are not attempted (they assume the failed one was done);
/// `complete` is then false.
///
/// ## JSON
/// ```
/// {"format": "cairn-grasp-schedule/1", "source": TEXT, "frame": "C",
///  "X_CR": {"position": [x, y, z], "quaternion": [w, x, y, z]},
///  "seed": S, "planner": NAME, "objects": [ID, ...],
///  "task": {"kind": "clear"} | {"kind": "retrieve", "target": ID},
///  "actions": [{"step": K, "hand": "left"|"right", "action": "brace"|"grasp"|"lift"|"release",
///               "object": ID, "grasp": "top"|"side"|"brace", "planned": BOOL,
///               "failure": "none"|"unreachable"|"no collision-free grasp"|"time budget",
///               "reason": TEXT, "pose": POSE, "opening": M, "path": [POSE, ...],
///               "path_length": M, "planning_time": S, "expected_success": P}, ...],
///  "complete": BOOL, "steps_planned": N, "steps_total": N, "held_at_end": [ID, ...],
///  "planning_time": S}
/// ```
/// POSE is {"position": [x, y, z], "quaternion": [w, x, y, z]} (m, unit quaternion) in frame C.
/// Readers require "format", "actions" (each with "step", "hand", "action", "object", "planned",
/// "pose", "path") and "complete"; other fields default as in the structs.

#include <Eigen/Geometry>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cairn/planner/grasp_candidate.h"
#include "cairn/planner/hand_model.h"
#include "cairn/reasoning/removal_plan.h"

namespace cairn::planner {

/// What an action does (see the file comment).
enum class GraspActionKind { kBrace, kGrasp, kLift, kRelease };
/// "brace", "grasp", "lift", "release".
const char* toString(GraspActionKind kind);

/// Why a step could not be planned.
enum class PlanningFailure { kNone, kUnreachable, kNoCollisionFreeGrasp, kTimeBudget };
/// "none", "unreachable", "no collision-free grasp", "time budget".
const char* toString(PlanningFailure failure);

/// One action of a schedule (see the file comment).
struct GraspAction {
  int step = 0;  ///< index of the removal plan's step it belongs to
  Hand hand = Hand::kLeft;
  GraspActionKind kind = GraspActionKind::kGrasp;
  int object_id = -1;
  GraspKind grasp = GraspKind::kTop;  ///< the candidate's kind (kBrace for brace / release)
  bool planned = true;
  PlanningFailure failure = PlanningFailure::kNone;
  std::string reason;                                      ///< empty when planned
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< X_CH at the object
  double opening = 0.0;                                    ///< finger opening at `pose`, m
  std::vector<Eigen::Isometry3d> path;  ///< X_CH waypoints, frame C (empty when not planned)
  double path_length = 0.0;             ///< pathLength with the hand's radius, m
  double planning_time = 0.0;           ///< wall time spent planning this action, s
  double expected_success = 1.0;        ///< 1 - the removal step's risk
};

/// A grasp schedule (see the file comment).
struct GraspSchedule {
  static constexpr const char* kFormat = "cairn-grasp-schedule/1";

  std::string source;                                      ///< the scene's source
  Eigen::Isometry3d X_CR = Eigen::Isometry3d::Identity();  ///< robot frame in C
  std::uint64_t seed = 0;                                  ///< planning seed
  std::string planner = "RRTConnect";
  std::vector<int> objects;          ///< the scene's object ids
  reasoning::RemovalTask task;       ///< the removal plan's task
  std::vector<GraspAction> actions;  ///< in execution order
  bool complete = false;             ///< every step of the plan was planned
  int steps_planned = 0;             ///< removal steps fully planned
  int steps_total = 0;               ///< removal steps in the plan
  std::vector<int> held_at_end;      ///< objects still braced at the end (from the plan)
  double planning_time = 0.0;        ///< wall time of the whole schedule, s

  /// The first action that is not planned, or nullptr.
  const GraspAction* firstFailure() const;
};

/// JSON of a pose: {"position": [3], "quaternion": [w, x, y, z]}.
nlohmann::json poseToJson(const Eigen::Isometry3d& X);
/// @throws InputError naming `what` when malformed (quaternion renormalized; zero norm rejected).
Eigen::Isometry3d poseFromJson(const nlohmann::json& j, const std::string& what);

/// The JSON form described in the file comment.
nlohmann::json toJson(const GraspSchedule& schedule);
/// Reads the JSON form.
/// @throws InputError naming the field when the document is not a "cairn-grasp-schedule/1"
///         schedule or a field is missing, of the wrong type or out of range.
GraspSchedule graspScheduleFromJson(const nlohmann::json& j);

}  // namespace cairn::planner
