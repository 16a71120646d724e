#pragma once
// Test helpers of the plan checker: hand-built scenes (synthetic::SceneBuilder's world frame W,
// table top z = 0; the default robot stands behind x = -0.6 and reaches x in [-0.65, 0.2]) as
// probabilistic scenes with small covariance, hand-written removal plans, and schedules made by
// the grasp planner from them, plus edits of schedules (swapping steps, dropping a brace).

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "cairn/perception/probabilistic_scene.h"
#include "cairn/planner/grasp_schedule.h"
#include "cairn/planner/grasp_scheduler.h"
#include "cairn/planner/planning_scene.h"
#include "cairn/reasoning/removal_plan.h"
#include "cairn/synthetic/scene_builder.h"
#include "reasoning/removal_scenes.h"

namespace cairn::checker::testing {

/// Position uncertainty of the test scenes, m (1 mm: objects inflate by 2 mm for collisions).
inline constexpr double kSigma = 0.001;

/// A stack: a flat box (2) with a smaller box (3) on top, and a can (4) beside them.
inline perception::ProbabilisticScene stackScene() {
  synthetic::SceneBuilder b;
  const int base = b.addBoxOnTable({0.16, 0.07, 0.05}, -0.30, 0.0);
  b.addBoxOn(base, {0.06, 0.06, 0.06}, 0.0, 0.0, 0.2);
  b.addUprightCylinderOnTable(0.035, 0.11, -0.15, 0.20);
  perception::ProbabilisticScene ps = cairn::testing::nearlyCertain(b.scene(), kSigma);
  ps.source = "stack";
  return ps;
}

/// The paper's Fig. 5 within the robot's reach: a support box (2), a board (3) whose centre of
/// mass overhangs the support, a can (4) standing on the board's supported end.
struct BraceScene {
  perception::ProbabilisticScene scene;
  int support = 2, board = 3, can = 4;
};
inline BraceScene braceScene() {
  synthetic::SceneBuilder b;
  BraceScene f;
  f.support = b.addBoxOnTable({0.2, 0.2, 0.1}, -0.35, 0.0);
  f.board = b.addBoxOn(f.support, {0.3, 0.1, 0.02}, 0.15, 0.0);
  f.can = b.addUprightCylinderOn(f.board, 0.04, 0.2, -0.11, 0.0);
  f.scene = cairn::testing::nearlyCertain(b.scene(), kSigma);
  f.scene.source = "brace";
  return f;
}

inline reasoning::RemovalStep removalStep(int remove, std::vector<int> brace = {}) {
  reasoning::RemovalStep s;
  s.remove = remove;
  s.brace = std::move(brace);
  return s;
}

/// A hand-written removal plan for `scene`.
inline reasoning::RemovalPlan plan(const perception::ProbabilisticScene& scene,
                                   reasoning::RemovalTask task,
                                   std::vector<reasoning::RemovalStep> steps,
                                   std::vector<int> held_at_end = {}) {
  reasoning::RemovalPlan p;
  p.task = task;
  for (const auto& o : scene.objects) p.objects.push_back(o.id);
  p.steps = std::move(steps);
  p.held_at_end = std::move(held_at_end);
  p.complete = true;
  return p;
}

/// The grasp planner's schedule of `plan` on `scene` (fixed seed).
inline planner::GraspSchedule schedule(const perception::ProbabilisticScene& scene,
                                       const reasoning::RemovalPlan& plan) {
  planner::GraspSchedulerOptions o;
  o.seed = 7;
  return planner::scheduleGrasps(planner::planningSceneFrom(scene), plan, o);
}

/// The safe schedule of the stack: top (3), bottom (2), can (4).
inline planner::GraspSchedule stackSchedule(const perception::ProbabilisticScene& scene) {
  return schedule(scene, plan(scene, reasoning::RemovalTask::clear(),
                              {removalStep(3), removalStep(2), removalStep(4)}));
}

/// The safe schedule of the brace scene: retrieve the can while the other hand braces the board,
/// which stays held at the end.
inline planner::GraspSchedule braceSchedule(const BraceScene& f) {
  return schedule(f.scene, plan(f.scene, reasoning::RemovalTask::retrieve(f.can),
                                {removalStep(f.can, {f.board})}, {f.board}));
}

/// Indices of the actions of removal step k (by the actions' `step` fields).
inline std::vector<std::size_t> actionsOfStep(const planner::GraspSchedule& s, int k) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < s.actions.size(); ++i) {
    if (s.actions[i].step == k) out.push_back(i);
  }
  return out;
}

/// The schedule with the action groups of steps a < b exchanged (and renumbered), as if the
/// planner had been asked for the other order. Both steps must be contiguous groups.
inline planner::GraspSchedule swapSteps(const planner::GraspSchedule& s, int a, int b) {
  std::vector<planner::GraspAction> before, first, middle, second, after;
  for (const planner::GraspAction& x : s.actions) {
    if (x.step < a) before.push_back(x);
    else if (x.step == a) first.push_back(x);
    else if (x.step < b) middle.push_back(x);
    else if (x.step == b) second.push_back(x);
    else after.push_back(x);
  }
  for (auto& x : first) x.step = b;
  for (auto& x : second) x.step = a;
  planner::GraspSchedule out = s;
  out.actions = before;
  out.actions.insert(out.actions.end(), second.begin(), second.end());
  out.actions.insert(out.actions.end(), middle.begin(), middle.end());
  out.actions.insert(out.actions.end(), first.begin(), first.end());
  out.actions.insert(out.actions.end(), after.begin(), after.end());
  return out;
}

/// The schedule without its brace and release actions of object `id`.
inline planner::GraspSchedule withoutBrace(const planner::GraspSchedule& s, int id) {
  planner::GraspSchedule out = s;
  out.actions.erase(std::remove_if(out.actions.begin(), out.actions.end(),
                                   [&](const planner::GraspAction& x) {
                                     return x.object_id == id &&
                                            (x.kind == planner::GraspActionKind::kBrace ||
                                             x.kind == planner::GraspActionKind::kRelease);
                                   }),
                    out.actions.end());
  out.held_at_end.clear();
  return out;
}

}  // namespace cairn::checker::testing
