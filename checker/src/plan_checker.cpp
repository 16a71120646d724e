#include "cairn/checker/plan_checker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include "cairn/checker/path_collision_check.h"
#include "cairn/checker/removal_simulation.h"
#include "cairn/checker/schedule_risk.h"
#include "cairn/checker/schedule_steps.h"
#include "cairn/core/error.h"
#include "cairn/core/random.h"
#include "cairn/planner/pose_path.h"
#include "cairn/reasoning/equilibrium_model.h"
#include "cairn/reasoning/support_graph.h"

namespace cairn::checker {
namespace {

using Clock = std::chrono::steady_clock;
using planner::GraspAction;
using planner::GraspActionKind;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string fmt(double v, int precision = 3) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

std::string idList(const std::vector<int>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size(); ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
  return s.empty() ? "none" : s;
}

std::string probabilities(const std::vector<ObjectProbability>& v, std::size_t max = 3) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < max; ++i) {
    s += (i ? ", " : "") + std::string("object ") + std::to_string(v[i].object) + " (p " +
         fmt(v[i].p, 2) + ")";
  }
  if (v.size() > max) s += ", ...";
  return s;
}

std::string describeAction(const GraspAction& a, int index) {
  return "action " + std::to_string(index) + " (" + planner::toString(a.kind) + " of object " +
         std::to_string(a.object_id) + " by the " + planner::toString(a.hand) + " hand)";
}

/// The hand model of the schedule: the options' robot placed where the schedule says (X_CR).
planner::HandModel scheduleHands(const perception::ProbabilisticScene& scene,
                                 const planner::GraspSchedule& schedule,
                                 const planner::HandModelOptions& options) {
  planner::HandModelOptions o = options;
  o.forward_C = schedule.X_CR.linear().col(0);
  o.torso_C = schedule.X_CR.translation();
  planner::HandModel hands(scene.table, scene.gravity, o);
  const double offset = (hands.X_CR().translation() - schedule.X_CR.translation()).norm();
  const double turn = planner::rotationAngle(hands.X_CR(), schedule.X_CR);
  throwInputErrorUnless(offset < 1e-3 && turn < 1e-2,
                        "the schedule's robot frame X_CR does not stand on the scene's table (" +
                            fmt(offset) + " m off the plane, " + fmt(turn * 180.0 / 3.14159265358979323846, 1) +
                            " deg from its upright; a schedule of another scene?)");
  return hands;
}

/// How far an action's pose may be from its path's end (start for lift / release), m and rad:
/// the JSON round trip of a pose (a renormalized quaternion) changes it by ~1e-16.
constexpr double kPoseTolerance = 1e-6;

/// Every grasp / brace pose lies at its object and at its path's end (see plan_checker.h).
void checkPosesAtObjects(const planner::GraspSchedule& schedule,
                         const planner::PlanningScene& planning,
                         const planner::HandModel& hands) {
  const double reach = 0.5 * hands.gripper().max_opening + hands.gripper().finger_thickness + 0.05;
  for (std::size_t i = 0; i < schedule.actions.size(); ++i) {
    const GraspAction& a = schedule.actions[i];
    if (!a.planned) break;
    if (!a.path.empty()) {
      // Brace and grasp paths end at the action's pose; lift and release paths leave from it.
      const bool ends = a.kind == GraspActionKind::kGrasp || a.kind == GraspActionKind::kBrace;
      const Eigen::Isometry3d& at = ends ? a.path.back() : a.path.front();
      const double gap = (at.translation() - a.pose.translation()).norm();
      const double turn = planner::rotationAngle(at, a.pose);
      throwInputErrorUnless(gap <= kPoseTolerance && turn <= kPoseTolerance, [&] {
        return "schedule " + describeAction(a, static_cast<int>(i)) + ": its pose is " +
               fmt(gap) + " m and " + fmt(turn * 180.0 / 3.14159265358979323846, 1) +
               " deg from the " + (ends ? "end" : "start") +
               " of its path (they must coincide; an edited schedule?)";
      });
    }
    if (a.kind != GraspActionKind::kGrasp && a.kind != GraspActionKind::kBrace) continue;
    const int k = planning.indexOf(a.object_id);
    if (k < 0) continue;  // reported by scheduleSteps
    const double d = planning.objects[k].primitive.signedDistance(a.pose.translation());
    throwInputErrorUnless(d <= reach, "schedule " + describeAction(a, static_cast<int>(i)) +
                                          ": its pose is " + fmt(d) + " m from the object (more "
                                          "than " + fmt(reach) + " m; a schedule of another "
                                          "scene?)");
  }
}

std::vector<ObjectProbability> fallFractions(const std::map<int, int>& counts, int n) {
  std::vector<ObjectProbability> out;
  for (const auto& [id, c] : counts) out.push_back({id, n > 0 ? double(c) / n : 0.0});
  std::stable_sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.p > y.p; });
  return out;
}

}  // namespace

PlanCheckReport checkPlan(const perception::ProbabilisticScene& scene,
                          const planner::GraspSchedule& schedule, const PlanCheckOptions& options) {
  const auto t0 = Clock::now();
  std::string why;
  if (!options.isValid(&why)) throw InputError("plan check options: " + why);

  const planner::PlanningScene planning =
      planner::planningSceneFrom(scene, options.collision.inflation);
  const std::vector<int> ids = planning.objectIds();
  throwInputErrorUnless(!ids.empty(), "plan check: the scene has no fitted object");
  const std::string where = scene.source.empty() ? "the scene" : "scene " + scene.source;
  if (!schedule.objects.empty()) {
    std::vector<int> theirs = schedule.objects;
    std::sort(theirs.begin(), theirs.end());
    throwInputErrorUnless(theirs == ids, "the schedule was made for objects " + idList(theirs) +
                                             " but " + where + " has " + idList(ids) +
                                             " (a schedule of another scene?)");
  }
  if (schedule.task.kind == reasoning::RemovalTask::Kind::kRetrieve) {
    throwInputErrorUnless(std::binary_search(ids.begin(), ids.end(), schedule.task.target), [&] {
      return "the schedule retrieves object " + std::to_string(schedule.task.target) +
             " but " + where + " has " + idList(ids) + " (a schedule of another scene?)";
    });
  }
  const ScheduleSteps steps = scheduleSteps(schedule, ids);
  const planner::HandModel hands = scheduleHands(scene, schedule, options.hands);
  checkPosesAtObjects(schedule, planning, hands);

  PlanCheckReport report;
  report.source = scene.source.empty() ? schedule.source : scene.source;
  report.samples = options.samples;
  report.seed = options.seed;
  report.epsilon = options.epsilon;
  report.physics = options.physics;
  report.physics_samples = options.physics ? options.physicsSamples() : 0;
  report.physics_epsilon = options.physicsEpsilon();
  report.max_translation_step = options.collision.max_translation_step;
  report.max_rotation_step = options.collision.max_rotation_step;
  report.hand_margin = options.collision.hand_margin;
  report.sweep_bound =
      options.collision.max_translation_step + hands.radius() * options.collision.max_rotation_step;
  report.held_at_end = steps.held_at_end;

  const auto progress = [&](const char* stage, int done, int total) {
    if (options.progress) options.progress(stage, done, total);
  };

  // 1. Paths.
  const auto tc = Clock::now();
  progress("paths", 0, 1);
  const std::vector<ActionCollision> collisions =
      checkScheduleCollisions(schedule, planning, hands, options.collision);
  report.collision_time = secondsSince(tc);
  progress("paths", 1, 1);
  std::map<int, const ActionCollision*> by_action;
  for (const ActionCollision& c : collisions) {
    by_action[c.action] = &c;
    report.poses_checked += c.poses_checked;
  }
  std::set<int> accounted;

  // 2. Risk.
  const auto tr = Clock::now();
  progress("risk", 0, 1);
  // The support graph's samples (plan_check_options.h): with `standing`, the draws that stand.
  reasoning::SupportGraphOptions sampling;
  sampling.samples = options.samples;
  sampling.seed = options.seed;
  sampling.threads = options.threads;
  sampling.standing = options.standing;
  sampling.analysis.contact = options.contact;
  sampling.analysis.equilibrium = options.equilibrium;
  const reasoning::SupportGraph graph = reasoning::estimateSupportGraph(scene, sampling);
  report.samples = graph.samples;
  report.standing = graph.standing;
  report.drawn = graph.drawn;
  report.stood = graph.stood;
  for (const std::string& w : graph.warnings) report.warnings.push_back("sampling: " + w);
  std::vector<Scene> samples;
  samples.reserve(static_cast<std::size_t>(graph.samples));
  for (int i = 0; i < graph.samples; ++i) samples.push_back(graph.sampleScene(i));
  const reasoning::EquilibriumModel model(samples, options.contact, options.equilibrium,
                                          options.threads);
  const ScheduleRisk risk = scheduleRisk(model, steps, options.epsilon);
  report.risk_time = secondsSince(tr);
  progress("risk", 1, 1);

  // 3. Physics.
  std::vector<std::map<int, int>> fallen_counts(steps.steps.size() + 1);
  std::vector<int> fall_samples(steps.steps.size() + 1, 0);
  int settled_samples = 0;
  if (options.physics) {
    const auto tp = Clock::now();
    std::vector<RemovalEvent> events;
    for (const ScheduleStep& s : steps.steps) {
      events.push_back({s.held_before, s.released, s.remove, s.brace});
    }
    if (!steps.final_releases.empty()) {
      std::vector<int> held = steps.held_at_end;
      held.insert(held.end(), steps.final_releases.begin(), steps.final_releases.end());
      std::sort(held.begin(), held.end());
      events.push_back({held, steps.final_releases, -1, steps.held_at_end});
    }
    const int simulated = std::min(options.physicsSamples(), static_cast<int>(samples.size()));
    for (int i = 0; i < simulated; ++i) {
      synthetic::SettleSummary summary;
      const Scene settled = synthetic::settle(samples[i], options.physics_options, &summary);
      // Not counted: a sample that never came to rest, or collapsed by itself while settling.
      const bool collapsed = summary.max_displacement > options.physics_collapse_distance;
      if (!summary.at_rest || collapsed) {
        ++(summary.at_rest ? report.physics_collapsed : report.physics_unsettled);
        progress("physics", i + 1, simulated);
        continue;
      }
      ++settled_samples;
      const std::vector<std::vector<int>> fell =
          simulateRemovals(settled, events, options.physics_options);
      for (std::size_t e = 0; e < fell.size(); ++e) {
        if (!fell[e].empty()) ++fall_samples[e];
        for (int id : fell[e]) ++fallen_counts[e][id];
      }
      progress("physics", i + 1, simulated);
    }
    report.physics_time = secondsSince(tp);
  }

  // Per step verdicts.
  for (std::size_t k = 0; k < steps.steps.size(); ++k) {
    const ScheduleStep& s = steps.steps[k];
    const EventRisk& e = risk.steps[k];
    StepCheck c;
    c.index = s.index;
    c.remove = s.remove;
    c.hand = s.hand;
    c.brace = s.brace;
    c.released = s.released;
    c.actions = s.actions;
    for (int a : s.actions) {
      accounted.insert(a);
      const auto it = by_action.find(a);
      if (it == by_action.end()) continue;
      c.poses_checked += it->second->poses_checked;
      if (!it->second->free && c.collision_free) {
        c.collision_free = false;
        c.collision = describeAction(schedule.actions[a], a) + ": " + it->second->problem;
      }
    }
    c.risk = e.risk;
    c.risk_ok = e.risk <= options.epsilon + 1e-12;
    c.at_risk = e.at_risk;
    c.risk_unbraced = e.risk_unbraced;
    c.would_move = e.would_move;
    c.brace_needed = e.risk_unbraced > options.epsilon + 1e-12;
    c.brace_present = !s.brace.empty();
    c.suggested_brace = e.suggested_brace;
    c.suggested_brace_risk = e.suggested_brace_risk;

    if (!c.collision_free) c.problems.push_back("path: " + c.collision);
    const bool brace_helps =
        c.suggested_brace >= 0 && c.suggested_brace_risk <= options.epsilon + 1e-12;
    if (!c.risk_ok && !c.brace_present && brace_helps) {
      c.problems.push_back("a brace is needed but none is held: removing object " +
                           std::to_string(s.remove) + " moves " + probabilities(c.at_risk) +
                           " (risk " + fmt(c.risk) + " > epsilon " + fmt(options.epsilon) +
                           "); bracing object " + std::to_string(c.suggested_brace) +
                           " gives risk " + fmt(c.suggested_brace_risk));
    } else if (!c.risk_ok) {
      std::string p = "risk " + fmt(c.risk) + " > epsilon " + fmt(options.epsilon) + ": " +
                      probabilities(c.at_risk) + " may lose the motionless state";
      if (!s.released.empty()) p += " (releasing " + idList(s.released) + " first)";
      if (c.brace_present) p += " although object(s) " + idList(s.brace) + " are braced";
      if (c.suggested_brace >= 0) {
        p += "; bracing object " + std::to_string(c.suggested_brace) +
             (c.brace_present ? " instead" : "") + " gives risk " + fmt(c.suggested_brace_risk);
      } else {
        p += "; no single brace (of an object not resting on it) lowers it";
      }
      c.problems.push_back(p);
    }
    if (options.physics) {
      StepPhysics ph;
      ph.samples = settled_samples;
      ph.fall_fraction = settled_samples > 0 ? double(fall_samples[k]) / settled_samples : 0.0;
      ph.fallen = fallFractions(fallen_counts[k], settled_samples);
      if (ph.fall_fraction > options.physicsEpsilon() + 1e-12) {
        c.problems.push_back("physics: something fell in " + fmt(100.0 * ph.fall_fraction, 0) +
                             " % of " + std::to_string(settled_samples) + " simulated samples (" +
                             probabilities(ph.fallen) + ")");
      }
      c.physics = ph;
    }
    c.safe = c.problems.empty();
    report.steps.push_back(std::move(c));
  }

  // Final releases.
  FinalReleaseCheck& fr = report.final_releases;
  fr.objects = steps.final_releases;
  fr.risk = risk.final_releases.risk;
  fr.at_risk = risk.final_releases.at_risk;
  for (int a : steps.final_release_actions) {
    const auto it = by_action.find(a);
    if (it != by_action.end() && !it->second->free && fr.collision_free) {
      fr.collision_free = false;
      fr.collision = describeAction(schedule.actions[a], a) + ": " + it->second->problem;
    }
  }
  if (!fr.collision_free) fr.problems.push_back("path: " + fr.collision);
  if (fr.risk > options.epsilon + 1e-12) {
    fr.problems.push_back("releasing " + idList(fr.objects) + " at the end: risk " +
                          fmt(fr.risk) + " > epsilon " + fmt(options.epsilon) + ": " +
                          probabilities(fr.at_risk) + " may lose the motionless state");
  }
  if (options.physics && !fr.objects.empty()) {
    const std::size_t e = steps.steps.size();
    fr.fall_fraction = settled_samples > 0 ? double(fall_samples[e]) / settled_samples : 0.0;
    if (*fr.fall_fraction > options.physicsEpsilon() + 1e-12) {
      fr.problems.push_back("physics: releasing " + idList(fr.objects) + " at the end, something "
                            "fell in " + fmt(100.0 * *fr.fall_fraction, 0) + " % of samples");
    }
  }
  fr.safe = fr.problems.empty();

  // Schedule-level problems.
  for (const ActionCollision& c : collisions) {
    if (!c.free && !accounted.count(c.action) &&
        std::find(steps.final_release_actions.begin(), steps.final_release_actions.end(),
                  c.action) == steps.final_release_actions.end()) {
      report.problems.push_back("path: " + describeAction(schedule.actions[c.action], c.action) +
                                ": " + c.problem);
    }
  }
  if (steps.first_unplanned >= 0) {
    const GraspAction& a = schedule.actions[steps.first_unplanned];
    report.problems.push_back("the schedule is incomplete: " +
                              describeAction(a, steps.first_unplanned) + " was not planned (" +
                              planner::toString(a.failure) +
                              (a.reason.empty() ? std::string() : ": " + a.reason) + ")");
  } else if (!schedule.complete) {
    report.problems.push_back("the schedule says it is not complete");
  }
  std::set<int> left(ids.begin(), ids.end());
  for (const ScheduleStep& s : steps.steps) left.erase(s.remove);
  if (schedule.task.kind == reasoning::RemovalTask::Kind::kClear) {
    if (!left.empty() && steps.first_unplanned < 0) {
      report.problems.push_back("the task (clear the table) is not achieved: objects " +
                                idList({left.begin(), left.end()}) + " stay on the table");
    }
  } else if (left.count(schedule.task.target) && steps.first_unplanned < 0) {
    report.problems.push_back("the task (retrieve object " + std::to_string(schedule.task.target) +
                              ") is not achieved: it is never lifted");
  }

  // Verdict.
  report.safe = report.problems.empty() && fr.safe;
  for (const StepCheck& c : report.steps) {
    if (!c.safe) {
      report.safe = false;
      if (report.first_failing_step < 0) {
        report.first_failing_step = c.index;
        report.first_failure = "step " + std::to_string(c.index) + " (remove object " +
                               std::to_string(c.remove) + " with the " +
                               planner::toString(c.hand) + " hand): " + c.problems.front();
      }
    }
  }
  if (report.first_failing_step < 0) {
    if (!fr.safe) {
      report.first_failure = "final releases: " + fr.problems.front();
    } else if (!report.problems.empty()) {
      report.first_failure = report.problems.front();
    }
  }
  report.total_time = secondsSince(t0);
  return report;
}

}  // namespace cairn::checker
