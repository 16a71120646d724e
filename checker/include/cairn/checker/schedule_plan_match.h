#pragma once
/// @file
/// Cross-check of a grasp schedule against the removal plan it claims to carry out (check-plan
/// --log, where the recording holds both).

#include <string>
#include <vector>

#include "cairn/planner/grasp_schedule.h"
#include "cairn/reasoning/removal_plan.h"

namespace cairn::checker {

/// Checks that `schedule` is one of `plan`: the same task and at most the plan's steps (every
/// action's step indexes one of them); returns where its removal order deviates from the plan
/// (step k's lift removing another object than the plan's step k), one line each. A deviating
/// schedule is still checked on its own merits (check-plan reports the deviations as warnings:
/// an executor may have reordered the plan, and the verdict is about what it executes).
/// @throws InputError naming the action, its step and the plan when the task differs or a step
///         is not one of the plan's.
std::vector<std::string> scheduleDeviationsFromPlan(const planner::GraspSchedule& schedule,
                                                    const RemovalPlan& plan);

}  // namespace cairn::checker
