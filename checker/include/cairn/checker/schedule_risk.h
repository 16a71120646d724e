#pragma once
/// @file
/// Monte Carlo risk of a schedule's removal steps on a stability model of its scene
/// (cairn/reasoning/stability_model.h; the checker uses the EquilibriumModel: the static
/// equilibrium of every sampled scene with the braced objects fixed like the table).
///
/// The execution model is the removal plan's (cairn/reasoning/removal_plan.h): step k starts with
/// the objects S still on the table and the holds H of the previous step; it lets go of its
/// releases (H shrinks to the kept holds K), then lifts `remove` while its braces B are held. An
/// object o of S, not held, *loses its state* in sample s during the step when it is not
/// motionless in s after the release (S, fixed K) or after the removal (S \ {remove}, fixed B)
/// but was motionless before the step (S, fixed H). The step's risk is the fraction of the m
/// samples in which some object loses its state. `risk_unbraced` is the same for the removal with
/// nothing held (fixed = {}); the suggested brace is the single object of S \ {remove} whose brace
/// (alone) gives the least risk. The final releases (after the last removal) are an event of
/// their own: S the objects left, H the holds after the last step, K the objects held at the end.

#include <vector>

#include "cairn/checker/plan_check_report.h"
#include "cairn/checker/schedule_steps.h"
#include "cairn/reasoning/stability_model.h"

namespace cairn::checker {

/// The risk of one event (see the file comment).
struct EventRisk {
  double risk = 0.0;
  std::vector<ObjectProbability> at_risk;  ///< most probable first
  double risk_unbraced = 0.0;              ///< removals only
  std::vector<ObjectProbability> would_move;
  int suggested_brace = -1;                ///< removals only; -1 when no single brace lowers it
  double suggested_brace_risk = 0.0;
};

/// Risks of every step and of the final releases.
struct ScheduleRisk {
  std::vector<EventRisk> steps;  ///< parallel to ScheduleSteps::steps
  EventRisk final_releases;
  int samples = 0;  ///< m
};

/// Evaluates `steps` on `model` (see the file comment). Objects of `steps` must be objects of
/// the model. The suggested brace is searched for the steps whose risk exceeds `epsilon`.
/// @throws InputError when a step names an object the model does not know, or removes or braces
///         an object no longer on the table.
ScheduleRisk scheduleRisk(const reasoning::StabilityModel& model, const ScheduleSteps& steps,
                          double epsilon);

}  // namespace cairn::checker
