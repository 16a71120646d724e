#include "cairn/planner/grasp_scheduler.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "brace_planner.h"
#include "cairn/core/error.h"
#include "pick_planner.h"
#include "schedule_context.h"

namespace cairn::planner {
namespace {

using detail::HandState;
using detail::Outcome;
using detail::ScheduleContext;

std::string idList(const std::vector<int>& ids) {
  std::string s = "{";
  for (size_t i = 0; i < ids.size(); ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
  return s + "}";
}

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

int failureRank(PlanningFailure f) {
  switch (f) {
    case PlanningFailure::kNone:
      return 0;
    case PlanningFailure::kUnreachable:
      return 1;
    case PlanningFailure::kNoCollisionFreeGrasp:
      return 2;
    case PlanningFailure::kTimeBudget:
      return 3;
  }
  return 0;
}

class Scheduler {
 public:
  Scheduler(const PlanningScene& scene, const reasoning::RemovalPlan& plan,
            const GraspSchedulerOptions& options, GraspSchedulerStats* stats)
      : scene_(scene), plan_(plan), o_(options), ctx_(scene, options, stats) {}

  GraspSchedule run() {
    const auto t0 = detail::Clock::now();
    GraspSchedule out;
    out.source = scene_.source;
    out.X_CR = ctx_.hands().X_CR();
    out.seed = o_.seed;
    out.planner = o_.motion.planner;
    out.objects = scene_.objectIds();
    out.task = plan_.task;
    out.steps_total = static_cast<int>(plan_.steps.size());
    out.held_at_end = plan_.held_at_end;
    out.complete = true;
    for (size_t k = 0; k < plan_.steps.size() && out.complete; ++k) {
      const reasoning::RemovalStep& step = plan_.steps[k];
      const double expected = std::clamp(1.0 - step.risk, 0.0, 1.0);
      Outcome done = planStep(static_cast<int>(k), step, expected);
      if (!done.ok) {
        out.actions.push_back(failureAction(static_cast<int>(k), done, expected));
        out.complete = false;
        break;
      }
      for (GraspAction& a : done.actions) out.actions.push_back(std::move(a));
      ++out.steps_planned;
      // Releases: braces the next step does not keep (after the last step: not held at end).
      const reasoning::RemovalStep* next =
          k + 1 < plan_.steps.size() ? &plan_.steps[k + 1] : nullptr;
      for (int h = 0; h < kHandCount; ++h) {
        const int held = ctx_.state(static_cast<Hand>(h)).holding;
        if (held < 0) continue;
        const bool keep = next ? (contains(next->brace, held) || next->remove == held)
                               : contains(plan_.held_at_end, held);
        if (keep) continue;
        Outcome rel = detail::planRelease(ctx_, static_cast<Hand>(h), static_cast<int>(k), expected);
        if (!rel.ok) {
          out.actions.push_back(failureAction(static_cast<int>(k), rel, expected));
          out.complete = false;
          break;
        }
        for (GraspAction& a : rel.actions) out.actions.push_back(std::move(a));
        ctx_.setHome(static_cast<Hand>(h));
      }
    }
    out.planning_time = detail::secondsSince(t0);
    return out;
  }

 private:
  GraspAction failureAction(int step, const Outcome& o, double expected) const {
    GraspAction a;
    a.step = step;
    a.hand = o.hand;
    a.kind = o.attempted;
    a.object_id = o.object;
    a.grasp = o.attempted == GraspActionKind::kBrace || o.attempted == GraspActionKind::kRelease
                  ? GraspKind::kBrace
                  : GraspKind::kTop;
    a.planned = false;
    a.failure =
        o.failure == PlanningFailure::kNone ? PlanningFailure::kNoCollisionFreeGrasp : o.failure;
    a.reason = o.reason;
    a.pose = ctx_.state(o.hand).pose;
    a.expected_success = expected;
    return a;
  }

  Outcome planStep(int k, const reasoning::RemovalStep& step, double expected) {
    if (scene_.indexOf(step.remove) < 0) {
      return ctx_.failed(
          Hand::kLeft, step.remove, GraspActionKind::kGrasp, PlanningFailure::kNoCollisionFreeGrasp,
          "object " + std::to_string(step.remove) + " has no fitted primitive: nothing to grasp");
    }
    int holder = -1;
    for (int h = 0; h < kHandCount; ++h) {
      if (ctx_.state(static_cast<Hand>(h)).holding == step.remove) holder = h;
    }
    std::vector<int> new_braces;
    for (int b : step.brace) {
      bool held = false;
      for (int h = 0; h < kHandCount; ++h) held = held || ctx_.state(static_cast<Hand>(h)).holding == b;
      if (!held) new_braces.push_back(b);
    }
    for (int b : new_braces) {
      if (scene_.indexOf(b) < 0) {
        return ctx_.failed(Hand::kLeft, b, GraspActionKind::kBrace,
                      PlanningFailure::kNoCollisionFreeGrasp,
                      "object " + std::to_string(b) + " has no fitted primitive: nothing to brace");
      }
    }

    Outcome best, worst_failure;
    bool have_best = false, have_failure = false;
    for (int p = 0; p < kHandCount; ++p) {
      if (holder >= 0 && p != holder) continue;
      if (holder < 0 && ctx_.state(static_cast<Hand>(p)).holding >= 0) continue;
      const Hand picker = static_cast<Hand>(p);
      const Hand bracer = otherHand(picker);
      if (!new_braces.empty() && ctx_.state(bracer).holding >= 0) continue;

      Outcome attempt;
      attempt.ok = true;
      if (!new_braces.empty()) {
        Outcome brace = detail::planBrace(ctx_, bracer, new_braces.front(), k, expected);
        if (!brace.ok) {
          attempt = brace;
        } else {
          ctx_.world().placeHandObstacle(bracer, brace.candidate.X_CH, brace.candidate.opening);
          Outcome pick = detail::planPick(ctx_, picker, step.remove, k, expected);
          const HandState& bs = ctx_.state(bracer);
          ctx_.world().placeHandObstacle(
              bracer, bs.pose, bs.holding >= 0 ? bs.brace.opening : ctx_.gripper().max_opening);
          if (!pick.ok) {
            attempt = pick;
          } else {
            attempt = brace;
            attempt.length += pick.length;
            for (GraspAction& a : pick.actions) attempt.actions.push_back(std::move(a));
          }
        }
      } else {
        attempt = detail::planPick(ctx_, picker, step.remove, k, expected);
      }
      if (attempt.ok) {
        if (!have_best || attempt.length < best.length) {
          best = std::move(attempt);
          have_best = true;
        }
      } else if (!have_failure ||
                 failureRank(attempt.failure) > failureRank(worst_failure.failure)) {
        worst_failure = std::move(attempt);
        have_failure = true;
      }
    }
    if (!have_best) {
      if (!have_failure) throw std::logic_error("grasp scheduler: no hand assignment to try");
      return worst_failure;
    }

    // Commit: the brace stays, the picking hand is home, the object is gone.
    for (const GraspAction& a : best.actions) {
      if (a.kind == GraspActionKind::kBrace) {
        HandState& s = ctx_.state(a.hand);
        s.holding = a.object_id;
        s.pose = a.pose;
        s.brace = best.candidate;
        ctx_.world().placeHandObstacle(a.hand, a.pose, a.opening);
      }
      if (a.kind == GraspActionKind::kLift) ctx_.setHome(a.hand);
    }
    ctx_.world().setObjectPresent(step.remove, false);
    return best;
  }

  const PlanningScene& scene_;
  const reasoning::RemovalPlan& plan_;
  const GraspSchedulerOptions& o_;
  ScheduleContext ctx_;
};

void validatePlan(const PlanningScene& scene, const reasoning::RemovalPlan& plan) {
  throwInputErrorUnless(!plan.steps.empty(), "removal plan has no steps: nothing to schedule");
  std::vector<int> known = scene.objectIds();
  known.insert(known.end(), scene.unmodelled.begin(), scene.unmodelled.end());
  std::sort(known.begin(), known.end());
  const std::string where = scene.source.empty() ? "the scene" : "scene " + scene.source;
  if (!plan.objects.empty()) {
    std::vector<int> planned = plan.objects;
    std::sort(planned.begin(), planned.end());
    throwInputErrorUnless(planned == known, "removal plan was made for objects " + idList(planned) +
                                                " but " + where + " has " + idList(known) +
                                                " (a plan of another scene?)");
  }
  std::vector<int> removed;
  for (size_t k = 0; k < plan.steps.size(); ++k) {
    const reasoning::RemovalStep& s = plan.steps[k];
    const std::string step = "removal plan step " + std::to_string(k) + ": ";
    throwInputErrorUnless(std::binary_search(known.begin(), known.end(), s.remove),
                          step + "object " + std::to_string(s.remove) + " is not in " + where +
                              " (unknown object; a plan of another scene?)");
    throwInputErrorUnless(!contains(removed, s.remove),
                          step + "object " + std::to_string(s.remove) + " is removed twice");
    throwInputErrorUnless(s.brace.size() <= 1,
                          step + "braces " + std::to_string(s.brace.size()) +
                              " objects; the two-handed robot can brace one while it picks");
    for (int b : s.brace) {
      throwInputErrorUnless(std::binary_search(known.begin(), known.end(), b),
                            step + "braced object " + std::to_string(b) + " is not in " + where +
                                " (unknown object; a plan of another scene?)");
      throwInputErrorUnless(b != s.remove,
                            step + "braces the object it removes (" + std::to_string(b) + ")");
      throwInputErrorUnless(!contains(removed, b), step + "braces object " + std::to_string(b) +
                                                       ", removed in an earlier step");
    }
    removed.push_back(s.remove);
  }
  for (int h : plan.held_at_end) {
    throwInputErrorUnless(std::binary_search(known.begin(), known.end(), h),
                          "removal plan: held_at_end names object " + std::to_string(h) +
                              ", which is not in " + where);
  }
}

}  // namespace

bool GraspSchedulerOptions::isValid(std::string* why) const {
  if (!hands.isValid(why)) return false;
  if (!candidates.isValid(why)) return false;
  if (!motion.isValid(why)) return false;
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!std::isfinite(carried_shrink) || carried_shrink < 0.0) {
    return fail("carried_shrink must be finite and >= 0");
  }
  if (!std::isfinite(lift_height) || lift_height <= 0.0) {
    return fail("lift_height must be finite and > 0");
  }
  if (max_planned_candidates < 1) return fail("max_planned_candidates must be >= 1");
  return true;
}

GraspSchedule scheduleGrasps(const PlanningScene& scene, const reasoning::RemovalPlan& plan,
                             const GraspSchedulerOptions& options, GraspSchedulerStats* stats) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("grasp scheduler options: " + why);
  const std::string problem = scene.problem();
  throwInputErrorUnless(problem.empty(), problem);
  validatePlan(scene, plan);
  Scheduler scheduler(scene, plan, options, stats);
  return scheduler.run();
}

}  // namespace cairn::planner
