#pragma once
/// @file
/// Internal to the grasp scheduler: planning a brace (a hand's flat pressed against an object's
/// side while the other hand picks) and its release, in a schedule's context.

#include "schedule_context.h"

namespace cairn::planner::detail {

/// Plans hand `h` to brace `object` for removal step `step`: brace candidates in order of
/// distance from the hand, checked for workspace and collision, then planned with OMPL; the
/// first that plans wins (Outcome::candidate holds it). The hand states are not changed.
Outcome planBrace(ScheduleContext& ctx, Hand h, int object, int step, double expected);

/// Plans hand `h`, which braces an object, backing off and returning home after step `step`.
Outcome planRelease(ScheduleContext& ctx, Hand h, int step, double expected);

}  // namespace cairn::planner::detail
