// Clearing trials on small scenes with known outcomes (cairn/eval/clearing_trial.h): rendered
// with Kinect noise, perceived, planned, executed in Bullet.
#include "cairn/eval/clearing_trial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cairn/core/error.h"
#include "cairn/eval/step_execution.h"
#include "cairn/eval/trial_report.h"
#include "cairn/pipeline/pipeline.h"
#include "cairn/pipeline/reperception.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/physics.h"
#include "cairn/synthetic/scene_builder.h"
#include "pipeline/fresh_agreement.h"
#include "reasoning/removal_scenes.h"

namespace cairn::eval {
namespace {

std::string describe(const SceneRun& run) {
  std::string s = run.run.key() + " end " + run.end + ":";
  for (const TrialStep& step : run.steps) {
    s += " [" + (step.refused ? "refused " + step.reason : "remove " + std::to_string(step.remove));
    for (int b : step.brace) s += " brace " + std::to_string(b);
    for (int m : step.disturbed) s += " MOVED " + std::to_string(m);
    s += "]";
  }
  return s;
}

TrialScene trialScene(const Scene& scene_W, const Eigen::Vector3d& eye_W,
                      const Eigen::Vector3d& target_W) {
  TrialScene t;
  t.name = "test";
  bool at_rest = false;
  t.scene_W = synthetic::settle(scene_W, synthetic::PhysicsOptions{}, &at_rest);
  EXPECT_TRUE(at_rest);
  t.X_WC = synthetic::lookAt(eye_W, target_W);
  return t;
}

// Fig. 5: a board overhanging its support, held down by a can on its other end (cairn synth's
// "top-down" structure), seen from the front-left and above.
TrialScene fig5Scene(const testing::Fig5& f) {
  return trialScene(f.scene, Eigen::Vector3d(0.25, -0.7, 0.6), Eigen::Vector3d(0.05, 0.0, 0.1));
}

TrialOptions smallOptions() {
  TrialOptions o;
  o.pipeline.graph.samples = 100;
  o.seed = 3;
  return o;
}

TEST(ClearingTrialTest, AStackIsClearedTopFirst) {
  synthetic::SceneBuilder b;
  const int bottom = b.addBoxOnTable({0.12, 0.12, 0.08}, 0.0, 0.0);
  const int middle = b.addBoxOn(bottom, {0.10, 0.10, 0.06});
  const int top = b.addBoxOn(middle, {0.08, 0.08, 0.05});
  const TrialScene scene =
      trialScene(b.scene(), Eigen::Vector3d(0.0, -0.6, 0.6), Eigen::Vector3d(0.0, 0.0, 0.1));
  const SceneTrial trial = runSceneTrial(scene, 0, {{TrialPolicy::kProb, 2}}, smallOptions());
  const SceneRun& run = trial.runs.at(0);
  SCOPED_TRACE(describe(run));
  EXPECT_TRUE(run.completedNoCollapse());
  ASSERT_EQ(run.steps.size(), 3u);
  EXPECT_EQ(run.steps[0].remove, top);
  EXPECT_EQ(run.steps[1].remove, middle);
  EXPECT_EQ(run.steps[2].remove, bottom);
}

TEST(ClearingTrialTest, Fig5RetrieveBracesWithTwoHandsAndRefusesWithOne) {
  const testing::Fig5 f = testing::fig5();
  TrialOptions options = smallOptions();
  options.task = reasoning::RemovalTask::Kind::kRetrieve;
  options.retrieve_target = f.can;
  const SceneTrial trial = runSceneTrial(
      fig5Scene(f), 0,
      {{TrialPolicy::kProb, 2}, {TrialPolicy::kProb, 1}, {TrialPolicy::kHeight, 1}}, options);
  const SceneRun& two = trial.runs.at(0);
  const SceneRun& one = trial.runs.at(1);
  const SceneRun& height = trial.runs.at(2);
  SCOPED_TRACE(describe(two) + "\n" + describe(one) + "\n" + describe(height));
  // Two hands: the board is braced while the can comes off; nothing moves.
  EXPECT_TRUE(two.completedNoCollapse());
  ASSERT_EQ(two.steps.size(), 1u);
  EXPECT_EQ(two.steps[0].remove, f.can);
  EXPECT_EQ(two.steps[0].brace, std::vector<int>{f.board});
  // One hand: the step is refused rather than taken; the oracle cannot do it either.
  ASSERT_EQ(one.steps.size(), 1u);
  EXPECT_TRUE(one.steps[0].refused);
  EXPECT_FALSE(one.steps[0].over_cautious);
  EXPECT_EQ(one.collapses(), 0);
  EXPECT_FALSE(one.task_done);
  // The naive pick takes the can without a brace and the board tips.
  ASSERT_FALSE(height.steps.empty());
  EXPECT_EQ(height.steps[0].remove, f.can);
  EXPECT_TRUE(height.steps[0].collapse());
  EXPECT_EQ(height.steps[0].disturbed, std::vector<int>{f.board});
}

TEST(ClearingTrialTest, HeightCollapsesOnFig5WhereProbClearsIt) {
  const testing::Fig5 f = testing::fig5();
  const TrialOptions options = smallOptions();
  const std::vector<PolicyRun> runs = {{TrialPolicy::kProb, 2}, {TrialPolicy::kHeight, 1}};
  const SceneTrial trial = runSceneTrial(fig5Scene(f), 0, runs, options);
  const SceneRun& prob = trial.runs.at(0);
  const SceneRun& height = trial.runs.at(1);
  SCOPED_TRACE(describe(prob) + "\n" + describe(height));
  EXPECT_TRUE(prob.completedNoCollapse());
  ASSERT_FALSE(prob.steps.empty());
  EXPECT_EQ(prob.steps[0].brace, std::vector<int>{f.board});
  EXPECT_GT(height.collapses(), 0);
  EXPECT_FALSE(height.completedNoCollapse());

  // The same seed gives the same trial.
  const SceneTrial again = runSceneTrial(fig5Scene(f), 0, runs, options);
  EXPECT_EQ(toJson(summarize({trial}, runs), {trial}, options)["scenes"],
            toJson(summarize({again}, runs), {again}, options)["scenes"]);
}

TEST(StepExecutionTest, ABraceKeptIntoTheNextStepHoldsTheBoard) {
  const testing::Fig5 f = testing::fig5();
  synthetic::SettleSummary settled;
  const Scene world = synthetic::settle(f.scene, synthetic::PhysicsOptions{}, &settled);
  ASSERT_TRUE(settled.at_rest);
  // The can off with the board braced and kept: nothing moves; released: the board tips.
  StepOutcome kept = executeStep(world, {{}, f.can, {f.board}, {f.board}}, {});
  EXPECT_TRUE(kept.disturbed.empty());
  EXPECT_EQ(kept.held, std::vector<int>{f.board});
  StepOutcome released = executeStep(world, {{}, f.can, {f.board}, {}}, {});
  EXPECT_EQ(released.disturbed, std::vector<int>{f.board});
  EXPECT_TRUE(released.held.empty());
  // The kept board is then lifted: the support stays.
  StepOutcome next = executeStep(kept.after, {kept.held, f.board, {}, {}}, {});
  EXPECT_TRUE(next.disturbed.empty());
  EXPECT_EQ(next.after.objects.size(), 1u);
}

// The kinematic lift: what rests on the lifted object goes up with it (10 cm), where taking it
// out at once only drops it by the support's height; the top of a stack lifted, or the can of
// Fig. 5 lifted with the board braced, disturbs nothing.
TEST(StepExecutionTest, ALiftCarriesWhatRestsOnTheLiftedObject) {
  synthetic::SceneBuilder b;
  const int bottom = b.addBoxOnTable({0.12, 0.12, 0.04}, 0.0, 0.0);
  const int top = b.addBoxOn(bottom, {0.08, 0.08, 0.05});
  synthetic::SettleSummary settled;
  const Scene world = synthetic::settle(b.scene(), synthetic::PhysicsOptions{}, &settled);
  ASSERT_TRUE(settled.at_rest);
  RemovalMotion lift;
  lift.kind = RemovalMotion::Kind::kLift;
  const StepOutcome out = executeStep(world, {{}, bottom, {}, {}}, {}, {});
  const StepOutcome lifted = executeStep(world, {{}, bottom, {}, {}}, {}, lift);
  EXPECT_EQ(out.disturbed, std::vector<int>{top});
  EXPECT_EQ(lifted.disturbed, std::vector<int>{top});
  EXPECT_LT(out.max_displacement, 0.07);
  EXPECT_GT(lifted.max_displacement, 0.09);
  EXPECT_TRUE(executeStep(world, {{}, top, {}, {}}, {}, lift).disturbed.empty());

  const testing::Fig5 f = testing::fig5();
  const Scene fig5 = synthetic::settle(f.scene, synthetic::PhysicsOptions{}, &settled);
  ASSERT_TRUE(settled.at_rest);
  EXPECT_TRUE(executeStep(fig5, {{}, f.can, {f.board}, {f.board}}, {}, lift).disturbed.empty());
  EXPECT_EQ(executeStep(fig5, {{}, f.can, {}, {}}, {}, lift).disturbed, std::vector<int>{f.board});
  lift.lift_speed = 0.0;
  EXPECT_THROW(executeStep(fig5, {{}, f.can, {}, {}}, {}, lift), InputError);
}

// Re-perception after a removal: an object far from the removed one keeps its fit, the one the
// removal uncovered is fitted again, and the support graph and the plan agree with a fresh
// perception of the same cloud (edge probabilities within Monte Carlo error).
TEST(ReperceptionTest, KeptFitsGiveTheGraphAndPlanOfAFreshPerception) {
  synthetic::SceneBuilder b;
  const int bottom = b.addBoxOnTable({0.12, 0.12, 0.08}, -0.12, 0.0);
  const int top = b.addBoxOn(bottom, {0.08, 0.08, 0.05});
  const int apart = b.addBoxOnTable({0.08, 0.10, 0.12}, 0.14, 0.02);
  synthetic::SettleSummary settled;
  const Scene world = synthetic::settle(b.scene(), synthetic::PhysicsOptions{}, &settled);
  ASSERT_TRUE(settled.at_rest);
  const Scene after = executeStep(world, {{}, top, {}, {}}, {}).after;
  const Eigen::Isometry3d X_WC =
      synthetic::lookAt(Eigen::Vector3d(0.0, -0.6, 0.6), Eigen::Vector3d(0.0, 0.0, 0.05));
  pipeline::PipelineOptions stages;
  stages.graph.samples = 200;
  Rng r0(1), r1(2);
  const perception::PointCloudScene before_cloud =
      pipeline::sceneFromCloud(synthetic::renderScene(world, X_WC, {}, {}, r0), "before", stages);
  const perception::PointCloudScene after_cloud =
      pipeline::sceneFromCloud(synthetic::renderScene(after, X_WC, {}, {}, r1), "after", stages);
  const perception::ProbabilisticScene fitted_before = pipeline::fit(before_cloud, stages);
  pipeline::ReperceptionReport report;
  const perception::ProbabilisticScene reused =
      pipeline::refit(after_cloud, before_cloud, fitted_before, stages, {}, &report);
  EXPECT_EQ(report.kept, std::vector<int>{apart});
  EXPECT_EQ(report.refitted, std::vector<int>{bottom});
  testing::expectFreshPerceptionResults(reused, after_cloud, stages);
}

// The trials use re-perception: after the first step the stack's untouched objects keep their
// fits, and the run is the one of fresh perception at every step.
TEST(ClearingTrialTest, ReperceptionKeepsFitsAndTheRunOfFreshPerception) {
  synthetic::SceneBuilder b;
  b.addBoxOnTable({0.10, 0.10, 0.10}, -0.14, 0.0);
  const int bottom = b.addBoxOnTable({0.12, 0.12, 0.08}, 0.10, 0.0);
  b.addBoxOn(bottom, {0.08, 0.08, 0.05});
  const TrialScene scene =
      trialScene(b.scene(), Eigen::Vector3d(0.0, -0.6, 0.6), Eigen::Vector3d(0.0, 0.0, 0.1));
  TrialOptions reuse = smallOptions(), fresh = smallOptions();
  fresh.reuse_fits = false;
  const std::vector<PolicyRun> runs = {{TrialPolicy::kProb, 2}};
  const SceneRun a = runSceneTrial(scene, 0, runs, reuse).runs.at(0);
  const SceneRun f = runSceneTrial(scene, 0, runs, fresh).runs.at(0);
  SCOPED_TRACE(describe(a) + "\n" + describe(f));
  EXPECT_TRUE(a.completedNoCollapse());
  ASSERT_EQ(a.steps.size(), f.steps.size());
  int kept = 0;
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    EXPECT_EQ(a.steps[k].remove, f.steps[k].remove);
    EXPECT_EQ(a.steps[k].brace, f.steps[k].brace);
    EXPECT_EQ(f.steps[k].kept_fits, 0);
    kept += a.steps[k].kept_fits;
  }
  EXPECT_EQ(a.steps.at(0).kept_fits, 0);
  EXPECT_GT(kept, 0);
}

TEST(StepExecutionTest, RejectsUnknownObjects) {
  const testing::Fig5 f = testing::fig5();
  EXPECT_THROW(executeStep(f.scene, {{}, 99, {}, {}}, {}), InputError);
  EXPECT_THROW(executeStep(f.scene, {{}, f.can, {f.can}, {}}, {}), InputError);
  EXPECT_THROW(executeStep(f.scene, {{}, f.can, {}, {f.board}}, {}), InputError);
}

}  // namespace
}  // namespace cairn::eval
