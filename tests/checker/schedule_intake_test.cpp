// check-plan's intake of a schedule: an action's pose must be where its path ends (brace, grasp)
// or starts (lift, release); a waypoint far away (or a tiny step) is refused before the dense
// poses are built; a retrieve task must name a scene object; a schedule must carry out its
// recorded plan. All are InputError (exit 2), not a verdict.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "cairn/checker/path_collision_check.h"
#include "cairn/checker/plan_checker.h"
#include "cairn/checker/schedule_plan_match.h"
#include "cairn/core/error.h"
#include "checker/checker_scenes.h"
#include "recording/recording_fixtures.h"

namespace cairn::checker {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

struct Stack {
  perception::ProbabilisticScene scene = testing::stackScene();
  planner::GraspSchedule schedule = testing::stackSchedule(scene);
};

const Stack& stack() {
  static const Stack s;
  return s;
}

PlanCheckOptions fewSamples() {
  PlanCheckOptions o;
  o.samples = 10;
  o.threads = 1;
  return o;
}

std::size_t firstOf(const planner::GraspSchedule& s, planner::GraspActionKind kind) {
  for (std::size_t i = 0; i < s.actions.size(); ++i) {
    if (s.actions[i].kind == kind) return i;
  }
  return s.actions.size();
}

TEST(ScheduleIntakeTest, PoseMustBeAtItsPathEnd) {
  const Stack& in = stack();
  ASSERT_TRUE(in.schedule.complete);
  EXPECT_TRUE(checkPlan(in.scene, in.schedule, fewSamples()).safe);

  planner::GraspSchedule rotated = in.schedule;
  const std::size_t g = firstOf(rotated, planner::GraspActionKind::kGrasp);
  ASSERT_LT(g, rotated.actions.size());
  rotated.actions[g].pose.linear() =
      rotated.actions[g].pose.linear() *
      Eigen::AngleAxisd(3.14159265358979323846, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const std::string e1 = errorOf([&] { checkPlan(in.scene, rotated, fewSamples()); });
  EXPECT_NE(e1.find("180.0 deg from the end of its path"), std::string::npos) << e1;

  planner::GraspSchedule shifted = in.schedule;
  const std::size_t l = firstOf(shifted, planner::GraspActionKind::kLift);
  ASSERT_LT(l, shifted.actions.size());
  shifted.actions[l].pose.translation().x() += 0.05;
  const std::string e2 = errorOf([&] { checkPlan(in.scene, shifted, fewSamples()); });
  EXPECT_NE(e2.find("0.050 m and 0.0 deg from the start of its path"), std::string::npos) << e2;
}

TEST(ScheduleIntakeTest, FarWaypointIsRefusedBeforeAllocating) {
  const Stack& in = stack();
  planner::GraspSchedule far = in.schedule;
  // 1000 km at 5 mm steps would be 2e8 dense poses (25 GB); refused from the count alone.
  const std::size_t g = firstOf(far, planner::GraspActionKind::kGrasp);
  auto& path = far.actions[g].path;
  Eigen::Isometry3d X = path.back();
  X.translation().x() = 1e6;
  path.insert(path.end() - 1, X);
  const std::string e = errorOf([&] { checkPlan(in.scene, far, fewSamples()); });
  EXPECT_NE(e.find("schedule action " + std::to_string(g) + ": a path of"), std::string::npos)
      << e;
  EXPECT_NE(e.find("cairn::limits::kMaxDensePoses"), std::string::npos) << e;

  // The same bound for a tiny step on a real path (--step-mm 1e-6).
  CollisionCheckOptions tiny;
  tiny.max_translation_step = 1e-9;
  EXPECT_NE(errorOf([&] { densePoses(in.schedule.actions[g].path, tiny); })
                .find("kMaxDensePoses"),
            std::string::npos);
}

TEST(ScheduleIntakeTest, RetrieveTargetMustBeASceneObject) {
  const Stack& in = stack();
  planner::GraspSchedule s = in.schedule;
  s.task = reasoning::RemovalTask::retrieve(99);
  EXPECT_NE(errorOf([&] { checkPlan(in.scene, s, fewSamples()); })
                .find("the schedule retrieves object 99"),
            std::string::npos);
}

TEST(ScheduleIntakeTest, ScheduleMustCarryOutItsPlan) {
  const Stack& in = stack();
  using testing::removalStep;
  const reasoning::RemovalPlan plan = testing::plan(
      in.scene, reasoning::RemovalTask::clear(), {removalStep(3), removalStep(2), removalStep(4)});
  EXPECT_EQ(errorOf([&] { requireScheduleOfPlan(in.schedule, plan); }), "");
  // Another order is not the recorded plan: refused, naming the action, its step and the ids.
  const reasoning::RemovalPlan other = testing::plan(
      in.scene, reasoning::RemovalTask::clear(), {removalStep(3), removalStep(4), removalStep(2)});
  const std::size_t first_of_step1 = testing::actionsOfStep(in.schedule, 1).front();
  const std::string reordered = errorOf([&] { requireScheduleOfPlan(in.schedule, other); });
  EXPECT_NE(reordered.find("schedule action " + std::to_string(first_of_step1) +
                           " (grasp of object 2): in step 1, where the plan step 1 removes "
                           "object 4"),
            std::string::npos)
      << reordered;
  // The planner's schedule with two steps swapped, against the plan it was made from.
  const std::string swapped =
      errorOf([&] { requireScheduleOfPlan(testing::swapSteps(in.schedule, 0, 1), plan); });
  EXPECT_NE(swapped.find("(grasp of object 2): in step 0, where the plan step 0 removes object 3"),
            std::string::npos)
      << swapped;
  // Actions out of step order.
  planner::GraspSchedule backwards = in.schedule;
  std::swap(backwards.actions.front(), backwards.actions.back());
  EXPECT_NE(errorOf([&] { requireScheduleOfPlan(backwards, plan); })
                .find("comes after an action of step"),
            std::string::npos);
  reasoning::RemovalPlan shorter = plan;
  shorter.steps.pop_back();
  EXPECT_NE(errorOf([&] { requireScheduleOfPlan(in.schedule, shorter); })
                .find("step 2 but the plan has 2 steps"),
            std::string::npos);
  reasoning::RemovalPlan retrieve = plan;
  retrieve.task = reasoning::RemovalTask::retrieve(4);
  EXPECT_NE(errorOf([&] { requireScheduleOfPlan(in.schedule, retrieve); })
                .find("is not its plan's (retrieve object 4)"),
            std::string::npos);
  // A complete schedule that leaves out the last step.
  planner::GraspSchedule cut = in.schedule;
  cut.actions.resize(testing::actionsOfStep(in.schedule, 2).front());
  EXPECT_NE(errorOf([&] { requireScheduleOfPlan(cut, plan); })
                .find("complete but lifts 2 object(s) for the 3 steps"),
            std::string::npos);
}

TEST(ScheduleIntakeTest, BracesAndReleasesMustBeThePlans) {
  const testing::BraceScene f = testing::braceScene();
  // Retrieve the can with the board braced, then let go of the board: brace, grasp, lift and
  // release all belong to step 0.
  const reasoning::RemovalPlan plan = testing::plan(
      f.scene, reasoning::RemovalTask::retrieve(f.can), {testing::removalStep(f.can, {f.board})});
  const planner::GraspSchedule s = testing::schedule(f.scene, plan);
  ASSERT_TRUE(s.complete);
  ASSERT_EQ(s.actions.back().kind, planner::GraspActionKind::kRelease);
  EXPECT_EQ(s.actions.back().step, 0);
  EXPECT_EQ(errorOf([&] { requireScheduleOfPlan(s, plan); }), "");
  // Without its brace the schedule is still the plan's (the verdict judges the missing brace).
  EXPECT_EQ(errorOf([&] { requireScheduleOfPlan(testing::withoutBrace(s, f.board), plan); }), "");

  // Through the DDS edge (check-plan --log), which restores the steps: the release stays in step
  // 0 (it was counted into step 1, one past the plan, before).
  dds::ScheduleContext context;
  context.scene = planner::planningSceneFrom(f.scene);
  context.plan = plan;
  const planner::GraspSchedule received =
      dds::fromMsg(dds::toMsg(s, recording::testing::headerOf("brace", 1), 7), {}, context)
          .schedule;
  ASSERT_EQ(received.actions.size(), s.actions.size());
  EXPECT_EQ(received.actions.back().step, 0);
  EXPECT_EQ(errorOf([&] { requireScheduleOfPlan(received, plan); }), "");

  planner::GraspSchedule other_brace = s;
  other_brace.actions.front().object_id = f.support;
  const std::string e1 = errorOf([&] { requireScheduleOfPlan(other_brace, plan); });
  EXPECT_NE(e1.find("(brace of object 2): in step 0, where the plan step 0 braces 3"),
            std::string::npos)
      << e1;
  planner::GraspSchedule other_release = s;
  other_release.actions.back().object_id = f.support;
  const std::string e2 = errorOf([&] { requireScheduleOfPlan(other_release, plan); });
  EXPECT_NE(e2.find("(release of object 2): in step 0, but the plan braces 3 up to that step"),
            std::string::npos)
      << e2;
}

}  // namespace
}  // namespace cairn::checker
