#pragma once
/// @file
/// Clearing trials: does a robot that follows a policy's steps clear the table (or retrieve an
/// object) without a collapse, in closed loop against the true world?
///
/// Loop, per scene and policy, until the task is done, the policy refuses, nothing more is
/// perceived, or max_steps:
///  1. the current true world is rendered from the scene's camera with the Kinect model
///     (synthetic::renderScene, noise as `render`; the render generator of step k is
///     splitSeed(seed, k), so the same world at the same step looks the same to every policy),
///     with the renderer's labels (labels mosd) or through the segmenter (labels none);
///  2. perception (pipeline load + fit; after the first step of a run, re-perception: the objects
///     whose points did not change since the run's previous perception keep their fits,
///     cairn/pipeline/reperception.h, unless reuse_fits is off) and the policy (cairn/eval/trial_policy.h) choose the next
///     step: the object to remove and the objects to brace; a planning policy plans the whole
///     task on what it perceives and takes the plan's first step, and *refuses* when that step is
///     not safe under its own model (risk > epsilon) or the planner finds nothing to do; while a
///     hand still holds an object (below) the robot follows the rest of that plan instead (the
///     planner knows nothing of holds), as long as the objects of the plan's next step are on
///     the table;
///  3. the step is executed in the true world (cairn/eval/step_execution.h), a brace kept held
///     into the next step when the plan's second step still needs it, or to the end when the
///     plan ends holding it (held_at_end; the plan's execution model); a run that ends holding
///     objects (a retrieval) ends so;
///  4. a step that disturbs any remaining object is a collapse;
///  5. the loop goes on from the world after the step (fallen objects stay where they fell; an
///     object off the table is gone).
/// Identical (world, step) pairs share one perception and one support graph, so the policies see
/// the same clouds and the cost is paid once; the times reported per step are those of the
/// shared computation.
///
/// Over-caution: a refusal although the oracle's plan on the true world has a safe first step.
/// Over-confidence: a step the policy called safe (height and random call every step safe) that
/// collapsed. Failure cause of a collapse, per disturbed object m after removing r (as far as it
/// can be told): "release" when m first moved as a hold was let go; "physics" when the true removal
/// of r alone from the world before the step does not move m (ground truth by removal: release of a
/// brace, friction, several supports gone); "not perceived" when m was not among the fitted objects
/// the policy saw (unseen, unfit, or with the segmenter merged into another segment); else "no
/// reasoning" for height and random; "missed edge" when the policy's model did not expect m to move
/// without a brace (its graph missed a true support); "risk bound" when it expected m might move
/// but took the risk (<= epsilon); otherwise "wrong edge" (its graph braced the wrong object).
///
/// Frames: true worlds in W (cairn synth), perception in the camera frame C. Determinism: every
/// random choice comes from `seed` (render noise per step, fitting, sampling, the random policy,
/// the retrieve target); results do not depend on the thread count.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cairn/eval/step_execution.h"
#include "cairn/eval/trial_policy.h"
#include "cairn/eval/trial_scene.h"
#include "cairn/perception/point_cloud_scene.h"
#include "cairn/pipeline/pipeline_options.h"
#include "cairn/pipeline/reperception.h"
#include "cairn/reasoning/removal_plan.h"
#include "cairn/synthetic/physics.h"
#include "cairn/synthetic/renderer.h"

namespace cairn::eval {

/// Options of the trials.
struct TrialOptions {
  reasoning::RemovalTask::Kind task = reasoning::RemovalTask::Kind::kClear;
  perception::LabelScheme labels =
      perception::LabelScheme::kMosd;  ///< kMosd: renderer labels; kNone: segmenter
  /// Perception and planning: fitter, support graph, removal planner (its `hands` is replaced
  /// by each PolicyRun's). The load options' `labels` are replaced by `labels` above.
  pipeline::PipelineOptions pipeline;
  synthetic::RenderOptions render;    ///< the sensor (noise on by default)
  synthetic::PhysicsOptions physics;  ///< execution and the true support graph
  RemovalMotion removal;              ///< how the removed object leaves (step_execution.h)
  std::uint64_t seed = 1;             ///< see the file comment
  /// Steps per scene at most (0: twice the objects plus two).
  int max_steps = 0;
  /// Retrieve: the true id of the object to retrieve (-1: drawn, see drawRetrieveTarget).
  int retrieve_target = -1;
  /// Re-perception: keep the fits of objects whose points did not change (see the file comment);
  /// false: every step fits every object afresh.
  bool reuse_fits = true;
  pipeline::ReperceptionOptions reperception;  ///< when an object's points count as unchanged

  /// True when usable; otherwise false with the reason in *why (if not null).
  bool isValid(std::string* why) const;
};

/// One executed or refused step.
struct TrialStep {
  int index = 0;                    ///< 0, 1, ...
  bool refused = false;             ///< the policy did not act (see `reason`)
  bool over_cautious = false;       ///< refused although the oracle had a safe step
  int remove = -1;                  ///< true object id removed (-1 when refused)
  std::vector<int> brace;           ///< true object ids braced
  bool claimed_safe = false;        ///< the policy's model called the step safe
  double risk = 0.0;                ///< the policy's risk of the step (0 for height / random)
  std::vector<int> disturbed;       ///< true ids of objects that moved (collapse when not empty)
  std::vector<int> fell_off;        ///< true ids of objects that left the table
  std::vector<std::string> causes;  ///< per disturbed object, its cause (see the file comment)
  std::string reason;               ///< the planner's reason, or why the policy refused
  double perception_seconds = 0.0;  ///< load + fit (or re-perception) of this step's cloud
  int kept_fits = 0;                ///< objects whose previous fit was kept (re-perception)
  int fitted = 0;                   ///< objects fitted in this step
  /// Of the objects fitted, those completed from the fitter's memory (re-perception).
  int recompleted_fits = 0;
  double planning_seconds = 0.0;    ///< graph + plan (oracle: true graph by removal + plan)
  bool collapse() const { return !disturbed.empty(); }
};

/// One policy on one scene.
struct SceneRun {
  PolicyRun run;
  std::vector<TrialStep> steps;
  bool task_done = false;  ///< table clear / target removed
  std::string end;         ///< "done", "refused", "nothing perceived", "target lost", ...
  int collapses() const;
  int removals() const;
  int braces() const;
  int disturbed() const;
  bool completedNoCollapse() const { return task_done && collapses() == 0; }
};

/// Every policy on one scene.
struct SceneTrial {
  std::string name;
  std::string category;
  int objects = 0;
  int target = -1;             ///< retrieve: the true id to retrieve
  std::vector<SceneRun> runs;  ///< in the order of the PolicyRun list
};

/// The retrieve target of a scene: an object that another object rests on or leans against in
/// the true support ground truth (by removal), drawn with `rng`; -1 when there is none.
int drawRetrieveTarget(const TrialScene& scene, const synthetic::PhysicsOptions& physics,
                       std::uint64_t seed);

/// Runs every policy of `runs` on `scene` (see the file comment). `scene_index` separates the
/// scenes' random streams. A retrieve task without a target gives runs with end "no target".
/// @throws InputError when the options are invalid or the scene is unusable.
SceneTrial runSceneTrial(const TrialScene& scene, int scene_index,
                         const std::vector<PolicyRun>& runs, const TrialOptions& options);

}  // namespace cairn::eval
