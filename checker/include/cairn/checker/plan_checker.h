#pragma once
/// @file
/// The offline plan checker: re-checks a grasp schedule against its scene, independently of how
/// the schedule was made (it reads neither the removal plan nor the planner's collision scene).
///
/// Checks, per removal step of the schedule (cairn/checker/schedule_steps.h):
/// 1. Paths: every action's path, densely, with FCL against the table, the remaining objects and
///    the other hand (cairn/checker/path_collision_check.h), at the resolution of
///    CollisionCheckOptions.
/// 2. Risk: M scenes sampled from the probabilistic scene; the static-equilibrium analysis of each
///    (EquilibriumModel) with the braced objects fixed gives the probability that the step makes
///    some unbraced remaining object lose its motionless state (cairn/checker/schedule_risk.h).
///    A step is safe when risk <= epsilon. A brace is *needed* when the removal without any hold
///    has risk > epsilon; a step that needs one and holds none fails with the brace that would
///    make it safe, when a single one does.
/// 3. Physics (optional): the first physicsSamples() of the same samples are settled in Bullet
///    (synthetic::settle; samples that do not come to rest are not counted) and the removals are
///    simulated in order with the braced objects fixed (cairn/checker/removal_simulation.h); per
///    step, the fraction of samples in which anything falls. A step is unsafe when it exceeds
///    physicsEpsilon().
/// The schedule is safe when every step and the final releases are safe, every action was planned
/// and the schedule achieves its task (clear: every object removed; retrieve: the target). The
/// report names the first failing step and why.
///
/// Consistency with the scene (violations throw InputError: bad input, not an unsafe plan): the
/// schedule's `objects` must be the scene's fitted objects, every action's object one of them, the
/// actions a well-formed sequence (scheduleSteps), the schedule's robot frame X_CR must stand on
/// the scene's table, and every grasp or brace pose must lie at its object (the TCP within
/// max_opening / 2 + finger_thickness + 5 cm of the object's mean surface), every action's pose
/// must be where its path ends (brace, grasp) or starts (lift, release) within 1e-6 m and rad,
/// a retrieve task's target must be a scene object, and no path may need more than
/// limits::kMaxDensePoses checked poses (cairn/core/limits.h).

#include "cairn/checker/plan_check_options.h"
#include "cairn/checker/plan_check_report.h"
#include "cairn/perception/probabilistic_scene.h"
#include "cairn/planner/grasp_schedule.h"

namespace cairn::checker {

/// Checks `schedule` against `scene` (see the file comment).
/// @throws InputError when the options are invalid, the scene has no fitted object, or the
///         schedule does not belong to the scene (see the file comment).
PlanCheckReport checkPlan(const perception::ProbabilisticScene& scene,
                          const planner::GraspSchedule& schedule,
                          const PlanCheckOptions& options = {});

}  // namespace cairn::checker
