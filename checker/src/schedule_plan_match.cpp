#include "cairn/checker/schedule_plan_match.h"

#include <string>
#include <vector>

#include "cairn/core/error.h"

namespace cairn::checker {

std::vector<std::string> scheduleDeviationsFromPlan(const planner::GraspSchedule& schedule,
                                                    const RemovalPlan& plan) {
  std::vector<std::string> deviations;
  const RemovalTask& a = schedule.task;
  const RemovalTask& b = plan.task;
  throwInputErrorUnless(a.kind == b.kind && (a.kind == RemovalTask::Kind::kClear || a.target == b.target),
                        [&] {
                          auto name = [](const RemovalTask& t) {
                            return t.kind == RemovalTask::Kind::kClear
                                       ? std::string("clear the table")
                                       : "retrieve object " + std::to_string(t.target);
                          };
                          return "the schedule's task (" + name(a) + ") is not its plan's (" +
                                 name(b) + ")";
                        });
  const int steps = static_cast<int>(plan.steps.size());
  for (std::size_t i = 0; i < schedule.actions.size(); ++i) {
    const planner::GraspAction& x = schedule.actions[i];
    const std::string who = "schedule action " + std::to_string(i) + " (" +
                            planner::toString(x.kind) + " of object " +
                            std::to_string(x.object_id) + ")";
    throwInputErrorUnless(x.step >= 0 && x.step < steps, [&] {
      return who + ": step " + std::to_string(x.step) + " but the plan has " +
             std::to_string(steps) + " steps";
    });
    if (x.kind != planner::GraspActionKind::kLift) continue;
    const int remove = plan.steps[static_cast<std::size_t>(x.step)].remove;
    if (x.object_id != remove) {
      deviations.push_back(who + ": lifts it in step " + std::to_string(x.step) +
                           ", where the plan removes object " + std::to_string(remove));
    }
  }
  return deviations;
}

}  // namespace cairn::checker
