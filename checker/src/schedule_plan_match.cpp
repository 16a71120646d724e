#include "cairn/checker/schedule_plan_match.h"

#include <algorithm>
#include <string>
#include <vector>

#include "cairn/core/error.h"

namespace cairn::checker {
namespace {

std::string taskName(const reasoning::RemovalTask& t) {
  return t.kind == reasoning::RemovalTask::Kind::kClear
             ? std::string("clear the table")
             : "retrieve object " + std::to_string(t.target);
}

std::string idList(const std::vector<int>& ids) {
  if (ids.empty()) return "none";
  std::string s;
  for (int id : ids) s += (s.empty() ? "" : ",") + std::to_string(id);
  return s;
}

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

}  // namespace

void requireScheduleOfPlan(const planner::GraspSchedule& schedule,
                           const reasoning::RemovalPlan& plan) {
  const reasoning::RemovalTask& a = schedule.task;
  const reasoning::RemovalTask& b = plan.task;
  throwInputErrorUnless(
      a.kind == b.kind && (a.kind == reasoning::RemovalTask::Kind::kClear || a.target == b.target),
      [&] {
        return "the schedule's task (" + taskName(a) + ") is not its plan's (" + taskName(b) + ")";
      });
  const int steps = static_cast<int>(plan.steps.size());
  int previous_step = 0;
  int lifts = 0;
  std::vector<int> braced;  // braces of the plan's steps up to the current one
  for (std::size_t i = 0; i < schedule.actions.size(); ++i) {
    const planner::GraspAction& x = schedule.actions[i];
    const std::string who = "schedule action " + std::to_string(i) + " (" +
                            planner::toString(x.kind) + " of object " +
                            std::to_string(x.object_id) + ")";
    throwInputErrorUnless(x.step >= 0 && x.step < steps, [&] {
      return who + ": step " + std::to_string(x.step) + " but the plan has " +
             std::to_string(steps) + " steps";
    });
    throwInputErrorUnless(x.step >= previous_step, [&] {
      return who + ": step " + std::to_string(x.step) + " comes after an action of step " +
             std::to_string(previous_step) + " (the plan's steps are done in order)";
    });
    for (int k = i == 0 ? 0 : previous_step + 1; k <= x.step; ++k) {
      const std::vector<int>& more = plan.steps[static_cast<std::size_t>(k)].brace;
      braced.insert(braced.end(), more.begin(), more.end());
    }
    previous_step = x.step;
    const reasoning::RemovalStep& step = plan.steps[static_cast<std::size_t>(x.step)];
    const std::string in_step = "plan step " + std::to_string(x.step);
    switch (x.kind) {
      case planner::GraspActionKind::kGrasp:
      case planner::GraspActionKind::kLift:
        throwInputErrorUnless(x.object_id == step.remove, [&] {
          return who + ": in step " + std::to_string(x.step) + ", where the " + in_step +
                 " removes object " + std::to_string(step.remove) +
                 " (a reordered or edited schedule, or the plan of another request?)";
        });
        if (x.kind == planner::GraspActionKind::kLift && x.planned) ++lifts;
        break;
      case planner::GraspActionKind::kBrace:
        throwInputErrorUnless(contains(step.brace, x.object_id), [&] {
          return who + ": in step " + std::to_string(x.step) + ", where the " + in_step +
                 " braces " + idList(step.brace);
        });
        break;
      case planner::GraspActionKind::kRelease:
        throwInputErrorUnless(contains(braced, x.object_id), [&] {
          return who + ": in step " + std::to_string(x.step) + ", but the plan braces " +
                 idList(braced) + " up to that step";
        });
        break;
    }
  }
  throwInputErrorUnless(!schedule.complete || lifts == steps, [&] {
    return "the schedule is complete but lifts " + std::to_string(lifts) + " object(s) for the " +
           std::to_string(steps) + " steps of its plan";
  });
}

}  // namespace cairn::checker
