#pragma once
/// @file
/// Cross-check of a grasp schedule against the removal plan it claims to carry out (check-plan
/// --log, where the recording holds both).

#include "cairn/planner/grasp_schedule.h"
#include "cairn/reasoning/removal_plan.h"

namespace cairn::checker {

/// Checks that `schedule` carries out `plan` as the grasp scheduler does (it never reorders a
/// plan: cairn/planner/grasp_scheduler.h): the same task; every action's step indexes one of the
/// plan's steps, in non-decreasing order; step k's grasp and lift take the object plan step k
/// removes, its brace holds one of step k's braces, a release lets go of a brace of step k or
/// an earlier step; a complete schedule lifts every step's object. A schedule that deviates
/// (reordered, edited, or paired with another plan) is not the plan the recording says was
/// checked, so it is refused rather than judged on its own merits.
/// @throws InputError naming the action (index, kind, object), its step and the plan's ids.
void requireScheduleOfPlan(const planner::GraspSchedule& schedule,
                           const reasoning::RemovalPlan& plan);

}  // namespace cairn::checker
