#pragma once
/// @file
/// GraspSchedule <-> cairn_msgs/GraspSchedule (the DDS edge of the grasp schedule).
///
/// The message (idl/dds/cairn_msgs/msg/GraspSchedule.idl, GraspAction.idl) carries per action the
/// hand, the kind, the object, the pose at the object, the path, the planning time, the expected
/// success, whether it was planned and why not; per schedule the header (scene sequence, source),
/// the request id and `complete`. It does not carry an action's removal-step index, finger
/// opening or grasp kind, nor the schedule's robot frame X_CR, object list, task and held objects.
/// fromMsg restores them from the schedule's scene (ScheduleContext), by the planner's own rules:
/// - step: removal steps are counted in execution order, a step ending with its lift (the
///   releases after a lift belong to that step, as the scheduler emits them);
/// - opening: brace and release fully open; grasp and lift: the object's mean width along the
///   closing direction y_H + 2 (inflation + finger_clearance), clamped to the gripper's range
///   (cairn/planner/grasp_candidate.h);
/// - grasp kind: brace for brace / release, "top" when z_H is within 45 degrees of straight down,
///   otherwise "side";
/// - X_CR: the robot placed on the scene's table with the context's hand options (the planner's
///   default placement); objects: the scene's; task and held_at_end: the context's plan when
///   given, otherwise "clear" when every object is lifted (else "retrieve" of the last object
///   lifted) and the objects braced and never released.
/// If the IDL gains these fields the conversion should carry them instead.

#include <cstdint>
#include <optional>

#include "cairn/dds/message_header.h"
#include "cairn/dds/message_limits.h"
#include "cairn/planner/grasp_candidate.h"
#include "cairn/planner/grasp_schedule.h"
#include "cairn/planner/hand_model.h"
#include "cairn/planner/planning_scene.h"
#include "cairn/reasoning/removal_plan.h"
#include "cairn_msgs/msg/GraspSchedule.h"

namespace cairn::dds {

/// What fromMsg takes from the schedule's scene (see the file comment).
struct ScheduleContext {
  planner::PlanningScene scene;                ///< the scene (graph of the same scene sequence)
  planner::HandModelOptions hands;             ///< the robot (planner defaults)
  planner::GraspCandidateOptions candidates;   ///< finger_clearance of the openings
  std::optional<reasoning::RemovalPlan> plan;  ///< the removal plan of the same sequence, if any
};

/// A received schedule with its header.
struct ScheduleMessage {
  MessageHeader header;
  std::uint32_t request_id = 0;
  planner::GraspSchedule schedule;
};

/// The message of `schedule` for the scene of `header`. @throws InputError as toMsg(header).
cairn_msgs::msg::GraspSchedule toMsg(const planner::GraspSchedule& schedule,
                                     const MessageHeader& header, std::uint32_t request_id);

/// The schedule of a received message (see the file comment for what is restored).
/// @throws InputError naming the action and field when the sample is unusable: an unknown hand
///         or action code, an object that is not in the context's scene (unknown id), a pose
///         that is not finite or has a zero quaternion, a planned action with no waypoints, more
///         than limits.max_steps * 8 actions or limits::kMaxPathWaypoints waypoints in one
///         path, a probability outside [0, 1], a negative or non-finite planning time, or a
///         string longer than limits.max_string; also when the context's scene is unusable.
ScheduleMessage fromMsg(const cairn_msgs::msg::GraspSchedule& msg, const MessageLimits& limits,
                        const ScheduleContext& context);

}  // namespace cairn::dds
