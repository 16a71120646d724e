#pragma once
/// @file
/// Cross-check of a grasp schedule against the removal plan it claims to carry out (check-plan
/// --log, where the recording holds both).

#include "cairn/planner/grasp_schedule.h"
#include "cairn/reasoning/removal_plan.h"

namespace cairn::checker {

/// Checks that `schedule` carries out `plan`: the same task, at most the plan's steps (every
/// action's step indexes one of them), and step k's lift removes the plan's step k object.
/// @throws InputError naming the action, its step and the objects that disagree.
void checkScheduleMatchesPlan(const planner::GraspSchedule& schedule, const RemovalPlan& plan);

}  // namespace cairn::checker
