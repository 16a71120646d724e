#pragma once
/// @file
/// Internal to the grasp scheduler: planning one pick (approach, grasp, lift and retreat home
/// with the object) in a schedule's context.

#include "schedule_context.h"

namespace cairn::planner::detail {

/// Plans the pick of `object` by hand `h` for removal step `step`: grasp candidates in order of
/// distance from the hand, each checked for workspace, collision (grasp, pre-grasp, approach,
/// lift with the object carried) and then planned with OMPL; the first that plans wins. A hand
/// bracing the object backs off to its pre-brace pose first. The context's world is left as it
/// was; the hand states are not changed (the caller commits). Frame C.
Outcome planPick(ScheduleContext& ctx, Hand h, int object, int step, double expected);

}  // namespace cairn::planner::detail
