// The offline plan checker on schedules made by the grasp planner from hand-written removal
// plans: a safe schedule passes; the same with two steps swapped (bottom before top) fails at
// that step; without its brace the Fig. 5 retrieval fails and names the brace; Bullet agrees;
// schedules that do not belong to the scene are bad input.
#include "cairn/checker/plan_checker.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>

#include "cairn/checker/path_collision_check.h"
#include "cairn/checker/schedule_steps.h"
#include "cairn/core/error.h"
#include "checker/checker_scenes.h"

namespace cairn::checker {
namespace {

using planner::GraspActionKind;
using planner::GraspSchedule;

PlanCheckOptions fastOptions(int samples = 40) {
  PlanCheckOptions o;
  o.samples = samples;
  o.seed = 3;
  return o;
}

// fastOptions with the Bullet simulation on.
PlanCheckOptions physicsOptions(int samples) {
  PlanCheckOptions o = fastOptions(samples);
  o.physics = true;
  return o;
}

TEST(PlanChecker, SafeStackSchedulePasses) {
  const perception::ProbabilisticScene scene = testing::stackScene();
  const GraspSchedule s = testing::stackSchedule(scene);
  ASSERT_TRUE(s.complete);
  const PlanCheckReport r = checkPlan(scene, s, fastOptions());
  SCOPED_TRACE(r.text());
  if (std::getenv("CAIRN_TEST_VERBOSE")) std::cout << r.text();
  EXPECT_TRUE(r.safe);
  EXPECT_EQ(r.first_failing_step, -1);
  ASSERT_EQ(r.steps.size(), 3u);
  EXPECT_EQ(r.steps[0].remove, 3);
  EXPECT_EQ(r.steps[1].remove, 2);
  EXPECT_EQ(r.steps[2].remove, 4);
  for (const StepCheck& c : r.steps) {
    EXPECT_TRUE(c.collision_free) << c.collision;
    EXPECT_GT(c.poses_checked, 20);
    EXPECT_LE(c.risk, 0.1);
    EXPECT_FALSE(c.brace_needed);
  }
  EXPECT_GT(r.poses_checked, 100);
  EXPECT_GT(r.sweep_bound, 0.005);
  EXPECT_LT(r.sweep_bound, 0.02);
  const nlohmann::json j = toJson(r);
  EXPECT_EQ(j["format"], "cairn-plan-check/1");
  EXPECT_EQ(j["safe"], true);
  EXPECT_EQ(j["steps"].size(), 3u);
}

TEST(PlanChecker, BottomBeforeTopFailsAtThatStep) {
  const perception::ProbabilisticScene scene = testing::stackScene();
  const GraspSchedule swapped = testing::swapSteps(testing::stackSchedule(scene), 0, 1);
  const PlanCheckReport r = checkPlan(scene, swapped, fastOptions());
  SCOPED_TRACE(r.text());
  EXPECT_FALSE(r.safe);
  ASSERT_EQ(r.steps.size(), 3u);
  EXPECT_EQ(r.steps[0].remove, 2);
  EXPECT_EQ(r.first_failing_step, 0);
  EXPECT_FALSE(r.steps[0].safe);
  // The top box loses its support in every sample.
  EXPECT_GT(r.steps[0].risk, 0.9);
  // Holding the top box while its support is pulled out would be carrying it: no brace helps.
  EXPECT_EQ(r.steps[0].suggested_brace, -1);
  ASSERT_FALSE(r.steps[0].at_risk.empty());
  EXPECT_EQ(r.steps[0].at_risk[0].object, 3);
  EXPECT_NE(r.first_failure.find("step 0"), std::string::npos);
  EXPECT_NE(r.first_failure.find("object 3"), std::string::npos);
}

TEST(PlanChecker, SwappedStackAlsoCollidesWhenTheBottomIsLiftedFirst) {
  // Dense re-check alone: lifting the bottom box drags it through the top one (or the hand,
  // planned without the top box, runs into it).
  const perception::ProbabilisticScene scene = testing::stackScene();
  const GraspSchedule swapped = testing::swapSteps(testing::stackSchedule(scene), 0, 1);
  const PlanCheckReport r = checkPlan(scene, swapped, fastOptions(4));
  EXPECT_FALSE(r.steps[0].collision_free);
  EXPECT_NE(r.steps[0].collision.find("object 3"), std::string::npos) << r.steps[0].collision;
}

TEST(PlanChecker, BracedRetrievalPassesAndWithoutTheBraceFails) {
  const testing::BraceScene f = testing::braceScene();
  const GraspSchedule braced = testing::braceSchedule(f);
  ASSERT_TRUE(braced.complete) << (braced.firstFailure() ? braced.firstFailure()->reason : "");
  const PlanCheckReport ok = checkPlan(f.scene, braced, fastOptions());
  SCOPED_TRACE(ok.text());
  EXPECT_TRUE(ok.safe);
  ASSERT_EQ(ok.steps.size(), 1u);
  EXPECT_EQ(ok.steps[0].brace, std::vector<int>{f.board});
  EXPECT_TRUE(ok.steps[0].brace_needed);
  EXPECT_TRUE(ok.steps[0].brace_present);
  EXPECT_EQ(ok.held_at_end, std::vector<int>{f.board});

  const GraspSchedule unbraced = testing::withoutBrace(braced, f.board);
  const PlanCheckReport bad = checkPlan(f.scene, unbraced, fastOptions());
  SCOPED_TRACE(bad.text());
  if (std::getenv("CAIRN_TEST_VERBOSE")) std::cout << ok.text() << bad.text();
  EXPECT_FALSE(bad.safe);
  EXPECT_EQ(bad.first_failing_step, 0);
  EXPECT_TRUE(bad.steps[0].brace_needed);
  EXPECT_FALSE(bad.steps[0].brace_present);
  EXPECT_GT(bad.steps[0].risk, 0.9);
  EXPECT_EQ(bad.steps[0].suggested_brace, f.board);
  EXPECT_LE(bad.steps[0].suggested_brace_risk, 0.1);
  EXPECT_NE(bad.first_failure.find("brace"), std::string::npos);
}

TEST(PlanChecker, ReleasingTheBoardAtTheEndIsUnsafe) {
  // Held at the end in the plan; a schedule that lets go of it makes the board tip.
  const testing::BraceScene f = testing::braceScene();
  const GraspSchedule released =
      testing::schedule(f.scene, testing::plan(f.scene, reasoning::RemovalTask::retrieve(f.can),
                                               {testing::removalStep(f.can, {f.board})}));
  ASSERT_TRUE(released.complete);
  const PlanCheckReport r = checkPlan(f.scene, released, fastOptions());
  SCOPED_TRACE(r.text());
  EXPECT_FALSE(r.safe);
  EXPECT_TRUE(r.steps[0].safe);
  EXPECT_EQ(r.final_releases.objects, std::vector<int>{f.board});
  EXPECT_GT(r.final_releases.risk, 0.9);
  EXPECT_NE(r.first_failure.find("final releases"), std::string::npos);
}

TEST(PlanChecker, PhysicsAgreesWithTheRisk) {
  const perception::ProbabilisticScene scene = testing::stackScene();
  const GraspSchedule safe = testing::stackSchedule(scene);
  PlanCheckOptions o = physicsOptions(6);
  const PlanCheckReport r = checkPlan(scene, safe, o);
  SCOPED_TRACE(r.text());
  EXPECT_TRUE(r.safe);
  // The upright can settles: every sample counts.
  EXPECT_EQ(r.physics_unsettled, 0);
  EXPECT_EQ(r.physics_collapsed, 0);
  for (const StepCheck& c : r.steps) {
    ASSERT_TRUE(c.physics.has_value());
    EXPECT_GT(c.physics->samples, 0);
    EXPECT_EQ(c.physics->fall_fraction, 0.0);
  }
  const PlanCheckReport swapped = checkPlan(scene, testing::swapSteps(safe, 0, 1), o);
  SCOPED_TRACE(swapped.text());
  if (std::getenv("CAIRN_TEST_VERBOSE")) std::cout << r.text() << swapped.text();
  ASSERT_TRUE(swapped.steps[0].physics.has_value());
  EXPECT_GT(swapped.steps[0].physics->fall_fraction, 0.5);
  ASSERT_FALSE(swapped.steps[0].physics->fallen.empty());
  EXPECT_EQ(swapped.steps[0].physics->fallen[0].object, 3);

  const testing::BraceScene f = testing::braceScene();
  const GraspSchedule braced = testing::braceSchedule(f);
  const PlanCheckReport held = checkPlan(f.scene, braced, o);
  SCOPED_TRACE(held.text());
  EXPECT_EQ(held.steps[0].physics->fall_fraction, 0.0);
  const PlanCheckReport dropped = checkPlan(f.scene, testing::withoutBrace(braced, f.board), o);
  SCOPED_TRACE(dropped.text());
  EXPECT_GT(dropped.steps[0].physics->fall_fraction, 0.5);
}

// A can lying on its side rolls from its first contact impulse unless something resists
// rolling: samples of a fitted can start slightly tilted or off the table and drop flat. The
// checker's physics has a small rolling friction, so they settle; without it most do not.
TEST(PlanChecker, LyingCanSettles) {
  synthetic::SceneBuilder b;
  const int can = b.addLyingCylinderOnTable(0.04, 0.16, -0.20, 0.10, 0.4);
  const perception::ProbabilisticScene scene = cairn::testing::nearlyCertain(b.scene(), 0.012);
  const GraspSchedule s = testing::schedule(
      scene, testing::plan(scene, reasoning::RemovalTask::clear(), {testing::removalStep(can)}));
  ASSERT_TRUE(s.complete);
  PlanCheckOptions o = physicsOptions(8);
  const PlanCheckReport r = checkPlan(scene, s, o);
  SCOPED_TRACE(r.text());
  EXPECT_EQ(r.physics_unsettled, 0);
  ASSERT_TRUE(r.steps.at(0).physics.has_value());
  EXPECT_EQ(r.steps[0].physics->samples + r.physics_collapsed, 8);
  o.physics_options.rolling_friction = 0.0;
  const PlanCheckReport rolling = checkPlan(scene, s, o);
  SCOPED_TRACE(rolling.text());
  EXPECT_GE(rolling.physics_unsettled, 3);
}

// A box whose centre overhangs the box it stands on falls while the sample settles, before any
// removal: such samples contradict the observed (standing) scene and are reported, not counted.
TEST(PlanChecker, SamplesThatCollapseBeforeAnyRemovalAreReportedNotCounted) {
  synthetic::SceneBuilder b;
  const int base = b.addBoxOnTable({0.10, 0.07, 0.05}, -0.30, 0.0);
  const int top = b.addBoxOn(base, {0.06, 0.06, 0.06}, 0.08, 0.0);  // centre 3 cm past the edge
  const perception::ProbabilisticScene scene =
      cairn::testing::nearlyCertain(b.scene(), testing::kSigma);
  const GraspSchedule s = testing::schedule(
      scene, testing::plan(scene, reasoning::RemovalTask::clear(),
                           {testing::removalStep(top), testing::removalStep(base)}));
  ASSERT_TRUE(s.complete);
  PlanCheckOptions o = physicsOptions(3);
  const PlanCheckReport r = checkPlan(scene, s, o);
  SCOPED_TRACE(r.text());
  EXPECT_EQ(r.physics_collapsed, 3);
  EXPECT_EQ(toJson(r)["physics_collapsed"], 3);
  EXPECT_NE(r.text().find("3 collapsed before any removal"), std::string::npos);
  for (const StepCheck& c : r.steps) {
    ASSERT_TRUE(c.physics.has_value());
    EXPECT_EQ(c.physics->samples, 0);
  }
}

TEST(PlanChecker, OptionsValidationNamesTheField) {
  PlanCheckOptions o;
  std::string why;
  EXPECT_TRUE(o.isValid(&why)) << why;
  o.physics_collapse_distance = 0.0;
  EXPECT_FALSE(o.isValid(&why));
  EXPECT_NE(why.find("physics_collapse_distance"), std::string::npos);
  o = PlanCheckOptions{};
  o.physics_epsilon = 2.0;
  EXPECT_FALSE(o.isValid(&why));
  EXPECT_NE(why.find("physics_epsilon"), std::string::npos);
}

TEST(PlanChecker, SameSeedSameReport) {
  const perception::ProbabilisticScene scene = testing::stackScene();
  const GraspSchedule s = testing::swapSteps(testing::stackSchedule(scene), 0, 1);
  PlanCheckOptions o = fastOptions(30);
  o.threads = 1;
  nlohmann::json a = toJson(checkPlan(scene, s, o));
  o.threads = 2;
  nlohmann::json b = toJson(checkPlan(scene, s, o));
  a.erase("timing");
  b.erase("timing");
  EXPECT_EQ(a, b);
}

TEST(PlanChecker, ScheduleOfAnotherSceneIsBadInput) {
  const perception::ProbabilisticScene stack = testing::stackScene();
  const testing::BraceScene f = testing::braceScene();
  // Same object ids (2, 3, 4), other geometry: the grasp poses are not at the objects.
  const GraspSchedule other = testing::braceSchedule(f);
  try {
    checkPlan(stack, other, fastOptions(4));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another scene"), std::string::npos) << e.what();
  }
  GraspSchedule unknown = testing::stackSchedule(stack);
  unknown.actions[1].object_id = 9;
  EXPECT_THROW(checkPlan(stack, unknown, fastOptions(4)), InputError);
  GraspSchedule more = testing::stackSchedule(stack);
  more.objects.push_back(5);
  EXPECT_THROW(checkPlan(stack, more, fastOptions(4)), InputError);
  GraspSchedule lift_first = testing::stackSchedule(stack);
  std::swap(lift_first.actions[0], lift_first.actions[1]);
  EXPECT_THROW(checkPlan(stack, lift_first, fastOptions(4)), InputError);
  PlanCheckOptions bad = fastOptions(4);
  bad.epsilon = 2.0;
  EXPECT_THROW(checkPlan(stack, testing::stackSchedule(stack), bad), InputError);
}

TEST(PlanChecker, IncompleteScheduleIsUnsafe) {
  const perception::ProbabilisticScene scene = testing::stackScene();
  GraspSchedule s = testing::stackSchedule(scene);
  // Cut after step 0 and mark the grasp of step 1 unplanned.
  const auto step1 = testing::actionsOfStep(s, 1);
  ASSERT_FALSE(step1.empty());
  s.actions.resize(step1.front() + 1);
  s.actions.back().planned = false;
  s.actions.back().failure = planner::PlanningFailure::kUnreachable;
  s.actions.back().reason = "test";
  s.actions.back().path.clear();
  s.complete = false;
  const PlanCheckReport r = checkPlan(scene, s, fastOptions(10));
  EXPECT_FALSE(r.safe);
  ASSERT_EQ(r.steps.size(), 1u);
  EXPECT_TRUE(r.steps[0].safe);
  EXPECT_NE(r.first_failure.find("incomplete"), std::string::npos) << r.first_failure;
}

TEST(ScheduleSteps, ReleasesBelongToTheNextStep) {
  const testing::BraceScene f = testing::braceScene();
  // Retrieve the board: the can with the board braced, then the board (by the bracing hand).
  const GraspSchedule s = testing::schedule(
      f.scene,
      testing::plan(f.scene, reasoning::RemovalTask::retrieve(f.board),
                    {testing::removalStep(f.can, {f.board}), testing::removalStep(f.board)}));
  ASSERT_TRUE(s.complete) << (s.firstFailure() ? s.firstFailure()->reason : "");
  const ScheduleSteps steps = scheduleSteps(s);
  ASSERT_EQ(steps.steps.size(), 2u);
  EXPECT_EQ(steps.steps[0].brace, std::vector<int>{f.board});
  EXPECT_TRUE(steps.steps[0].held_before.empty());
  EXPECT_EQ(steps.steps[1].remove, f.board);
  EXPECT_EQ(steps.steps[1].held_before, std::vector<int>{f.board});
  EXPECT_TRUE(steps.steps[1].released.empty());
  EXPECT_TRUE(steps.steps[1].brace.empty());
  EXPECT_TRUE(steps.held_at_end.empty());
  EXPECT_TRUE(steps.final_releases.empty());
  const PlanCheckReport r = checkPlan(f.scene, s, fastOptions(20));
  SCOPED_TRACE(r.text());
  EXPECT_TRUE(r.safe);
}

TEST(PathCollisionCheck, DensePosesRespectTheResolution) {
  CollisionCheckOptions o;
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = a;
  b.translation() = Eigen::Vector3d(0.1, 0, 0);
  b.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto poses = densePoses({a, b}, o);
  // 0.5 rad / 2 deg = 14.3 -> 15 parts; 0.1 m / 5 mm = 20 parts.
  EXPECT_EQ(poses.size(), 21u);
  for (std::size_t k = 1; k < poses.size(); ++k) {
    EXPECT_LE((poses[k].translation() - poses[k - 1].translation()).norm(), 0.005 + 1e-12);
  }
}

}  // namespace
}  // namespace cairn::checker
