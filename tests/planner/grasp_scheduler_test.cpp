#include "cairn/planner/grasp_scheduler.h"

#include <gtest/gtest.h>

#include <string>

#include "cairn/core/error.h"
#include "planner/planner_scenes.h"
#include "planner/schedule_checker.h"
#include "reasoning/scene_builders.h"

namespace cairn::planner {
namespace {

using testing::clearInOrder;
using testing::makePlan;
using testing::recheckSchedule;
using testing::step;

HandModel handsFor(const PlanningScene& scene, const GraspSchedulerOptions& o = {}) {
  return HandModel(scene.table, scene.gravity, o.hands);
}

// Every action planned, every path re-checked densely and independently.
void expectCompleteAndFree(const GraspSchedule& s, const PlanningScene& scene,
                           const GraspSchedulerOptions& o = {}) {
  const GraspAction* failure = s.firstFailure();
  ASSERT_TRUE(s.complete) << (failure ? failure->reason : "no failed action");
  EXPECT_EQ(s.steps_planned, s.steps_total);
  testing::CheckOptions check;
  check.carried_shrink = o.carried_shrink;
  EXPECT_EQ(recheckSchedule(s, scene, handsFor(scene, o), check), "");
  for (const GraspAction& a : s.actions) {
    EXPECT_TRUE(a.planned);
    EXPECT_GE(a.path.size(), 2u);
    EXPECT_GT(a.path_length, 0.0);
  }
}

// The kinds of the actions, e.g. "brace:2:left grasp:3:right ...".
std::string sequence(const GraspSchedule& s) {
  std::string out;
  for (const GraspAction& a : s.actions) {
    out += std::string(out.empty() ? "" : " ") + toString(a.kind) + ":" +
           std::to_string(a.object_id) + ":" + toString(a.hand);
  }
  return out;
}

TEST(GraspScheduler, SideBySideObjectsGiveCollisionFreeSchedule) {
  const PlanningScene scene = testing::sideBySide();
  const reasoning::RemovalPlan plan = clearInOrder(scene, {2, 3, 4});
  GraspSchedulerStats stats;
  const GraspSchedule s = scheduleGrasps(scene, plan, {}, &stats);
  expectCompleteAndFree(s, scene);
  ASSERT_EQ(s.actions.size(), 6u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(s.actions[2 * k].kind, GraspActionKind::kGrasp);
    EXPECT_EQ(s.actions[2 * k + 1].kind, GraspActionKind::kLift);
    EXPECT_EQ(s.actions[2 * k].object_id, plan.steps[k].remove);
    EXPECT_EQ(s.actions[2 * k].hand, s.actions[2 * k + 1].hand);
  }
  // The box at y = +0.12 (robot's left) is taken by the left hand, the can at y = -0.10 by the
  // right one: assignment by path cost.
  EXPECT_EQ(s.actions[0].hand, Hand::kLeft);
  EXPECT_EQ(s.actions[2].hand, Hand::kRight);
  EXPECT_GT(stats.candidates_considered, 0);
}

TEST(GraspScheduler, DenseRecheckCatchesAPathThroughAnObject) {
  // The checker itself: a grasp path bent through the can must be reported.
  const PlanningScene scene = testing::sideBySide();
  GraspSchedule s = scheduleGrasps(scene, clearInOrder(scene, {2, 3, 4}));
  ASSERT_TRUE(s.complete);
  const HandModel hands = handsFor(scene);
  ASSERT_EQ(recheckSchedule(s, scene, hands), "");
  GraspAction& grasp = s.actions[0];
  Eigen::Isometry3d through = grasp.path[1];
  through.translation() = scene.objects[scene.indexOf(3)].primitive.center();
  grasp.path.insert(grasp.path.begin() + 1, through);
  EXPECT_NE(recheckSchedule(s, scene, hands).find("hits object 3"), std::string::npos)
      << recheckSchedule(s, scene, hands);
}

TEST(GraspScheduler, StackIsClearedTopFirstWithoutCollisions) {
  const PlanningScene scene = testing::stack();
  const GraspSchedule s = scheduleGrasps(scene, clearInOrder(scene, {3, 2, 4}));
  expectCompleteAndFree(s, scene);
  EXPECT_EQ(s.actions.size(), 6u);
}

TEST(GraspScheduler, WalledTargetIsReachedAroundTheWall) {
  const PlanningScene scene = testing::walled();
  GraspSchedulerStats stats;
  const GraspSchedule s = scheduleGrasps(scene, makePlan(scene, {step(2)}), {}, &stats);
  expectCompleteAndFree(s, scene);
  // At least one query needed OMPL (the straight way is blocked by the wall).
  EXPECT_GT(stats.ompl_queries, stats.direct_paths);
  bool detour = false;
  for (const GraspAction& a : s.actions) detour = detour || a.path.size() > 3;
  EXPECT_TRUE(detour);
}

TEST(GraspScheduler, PathsPlannedByOmplOnlyAreCollisionFree) {
  for (const char* planner : {"RRTConnect", "RRT", "BiTRRT", "KPIECE1"}) {
    SCOPED_TRACE(planner);
    GraspSchedulerOptions o;
    o.motion.try_straight = false;
    o.motion.planner = planner;
    o.seed = 7;
    const PlanningScene scene = testing::sideBySide();
    GraspSchedulerStats stats;
    const GraspSchedule s = scheduleGrasps(scene, clearInOrder(scene, {2, 3, 4}), o, &stats);
    expectCompleteAndFree(s, scene, o);
    EXPECT_EQ(stats.direct_paths, 0);
    EXPECT_EQ(s.planner, planner);
  }
}

TEST(GraspScheduler, SurroundedObjectIsReportedWithReason) {
  const PlanningScene scene = testing::surrounded();
  const GraspSchedule s = scheduleGrasps(scene, makePlan(scene, {step(2), step(3)}));
  EXPECT_FALSE(s.complete);
  EXPECT_EQ(s.steps_planned, 0);
  ASSERT_EQ(s.actions.size(), 1u);
  const GraspAction& a = s.actions[0];
  EXPECT_FALSE(a.planned);
  EXPECT_EQ(a.object_id, 2);
  EXPECT_EQ(a.kind, GraspActionKind::kGrasp);
  EXPECT_EQ(a.failure, PlanningFailure::kNoCollisionFreeGrasp);
  EXPECT_NE(a.reason.find("collide"), std::string::npos) << a.reason;
  EXPECT_NE(a.reason.find("object"), std::string::npos) << a.reason;
  EXPECT_TRUE(a.path.empty());
}

TEST(GraspScheduler, ObjectBeyondBothWorkspacesIsUnreachable) {
  synthetic::SceneBuilder b;
  b.addBoxOnTable({0.05, 0.05, 0.08}, 0.45, 0.0);  // x_R = 1.1 m
  const PlanningScene scene = planningSceneFrom(b.scene(), 0.0, "far");
  const GraspSchedule s = scheduleGrasps(scene, makePlan(scene, {step(2)}));
  EXPECT_FALSE(s.complete);
  ASSERT_EQ(s.actions.size(), 1u);
  EXPECT_EQ(s.actions[0].failure, PlanningFailure::kUnreachable);
  EXPECT_NE(s.actions[0].reason.find("workspace"), std::string::npos) << s.actions[0].reason;
}

TEST(GraspScheduler, ObjectWiderThanTheOpeningSaysHowWide) {
  synthetic::SceneBuilder b;
  b.addBoxOnTable({0.14, 0.22, 0.12}, 0.0, 0.0);  // 12 cm at its narrowest: no grip fits 10 cm
  const PlanningScene scene = planningSceneFrom(b.scene(), 0.0, "wide");
  const GraspSchedule s = scheduleGrasps(scene, makePlan(scene, {step(2)}));
  ASSERT_FALSE(s.complete);
  ASSERT_EQ(s.actions.size(), 1u);
  const GraspAction& a = s.actions[0];
  EXPECT_EQ(a.failure, PlanningFailure::kNoCollisionFreeGrasp);
  EXPECT_NE(a.reason.find("0.12 m across at its narrowest, 0.136 m with the finger clearance"),
            std::string::npos)
      << a.reason;
  EXPECT_NE(a.reason.find("opens up to 0.1 m"), std::string::npos) << a.reason;
}
TEST(GraspScheduler, TinyIterationBudgetIsReportedAsTimeBudget) {
  GraspSchedulerOptions o;
  o.motion.try_straight = false;
  o.motion.iteration_budget = 1;
  o.max_planned_candidates = 2;
  const PlanningScene scene = testing::walled();
  const GraspSchedule s = scheduleGrasps(scene, makePlan(scene, {step(2)}), o);
  ASSERT_FALSE(s.complete);
  const GraspAction* f = s.firstFailure();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->failure, PlanningFailure::kTimeBudget);
  EXPECT_NE(f->reason.find("budget"), std::string::npos) << f->reason;
}

TEST(GraspScheduler, BraceByTheOtherHandComesFirstAndIsReleasedAfterTheLift) {
  const PlanningScene scene = testing::bracing();
  // Retrieve the can (3) while the box (2) is braced; nothing held at the end.
  const reasoning::RemovalPlan plan = makePlan(scene, {step(3, {2}, 0.02)});
  const GraspSchedule s = scheduleGrasps(scene, plan);
  expectCompleteAndFree(s, scene);
  ASSERT_EQ(s.actions.size(), 4u) << sequence(s);
  EXPECT_EQ(s.actions[0].kind, GraspActionKind::kBrace);
  EXPECT_EQ(s.actions[0].object_id, 2);
  EXPECT_EQ(s.actions[0].grasp, GraspKind::kBrace);
  EXPECT_EQ(s.actions[1].kind, GraspActionKind::kGrasp);
  EXPECT_EQ(s.actions[1].object_id, 3);
  EXPECT_EQ(s.actions[2].kind, GraspActionKind::kLift);
  EXPECT_EQ(s.actions[3].kind, GraspActionKind::kRelease);
  EXPECT_EQ(s.actions[3].object_id, 2);
  EXPECT_NE(s.actions[0].hand, s.actions[1].hand);
  EXPECT_EQ(s.actions[0].hand, s.actions[3].hand);
  for (const GraspAction& a : s.actions) EXPECT_DOUBLE_EQ(a.expected_success, 0.98);
  // The brace ends at the brace pose, with the flat of the hand next to the box face.
  EXPECT_TRUE(s.actions[0].path.back().isApprox(s.actions[0].pose));
  EXPECT_TRUE(s.actions[3].path.front().isApprox(s.actions[0].pose));
}

TEST(GraspScheduler, BraceKeptUntilTheHandThatHeldItLiftsIt) {
  const PlanningScene scene = testing::bracing();
  const reasoning::RemovalPlan plan = makePlan(scene, {step(3, {2}, 0.05), step(2)});
  const GraspSchedule s = scheduleGrasps(scene, plan);
  expectCompleteAndFree(s, scene);
  ASSERT_EQ(s.actions.size(), 5u) << sequence(s);
  const Hand bracer = s.actions[0].hand;
  EXPECT_EQ(s.actions[0].kind, GraspActionKind::kBrace);
  EXPECT_EQ(s.actions[3].kind, GraspActionKind::kGrasp);
  EXPECT_EQ(s.actions[3].object_id, 2);
  EXPECT_EQ(s.actions[3].hand, bracer);  // no release: the bracing hand takes it
  EXPECT_TRUE(s.actions[3].path.front().isApprox(s.actions[0].pose));
  EXPECT_EQ(s.actions[4].kind, GraspActionKind::kLift);
  EXPECT_DOUBLE_EQ(s.actions[3].expected_success, 1.0);
  EXPECT_DOUBLE_EQ(s.actions[1].expected_success, 0.95);
}

TEST(GraspScheduler, HeldAtEndIsNotReleased) {
  const PlanningScene scene = testing::bracing();
  const GraspSchedule s = scheduleGrasps(scene, makePlan(scene, {step(3, {2})}, {2}));
  expectCompleteAndFree(s, scene);
  EXPECT_EQ(sequence(s).find("release"), std::string::npos) << sequence(s);
  EXPECT_EQ(s.held_at_end, std::vector<int>{2});
}

nlohmann::json withoutTimes(nlohmann::json j) {
  j.erase("planning_time");
  for (auto& a : j["actions"]) a.erase("planning_time");
  return j;
}

TEST(GraspScheduler, SameSeedGivesSameSchedule) {
  GraspSchedulerOptions o;
  o.motion.try_straight = false;  // every path from OMPL
  o.seed = 42;
  const PlanningScene scene = testing::walled();
  const reasoning::RemovalPlan plan = makePlan(scene, {step(2), step(3)});
  const nlohmann::json a = withoutTimes(toJson(scheduleGrasps(scene, plan, o)));
  const nlohmann::json b = withoutTimes(toJson(scheduleGrasps(scene, plan, o)));
  EXPECT_EQ(a, b);
  EXPECT_EQ(a["seed"], 42);
  o.seed = 43;
  const nlohmann::json c = withoutTimes(toJson(scheduleGrasps(scene, plan, o)));
  EXPECT_NE(a["actions"], c["actions"]);  // other random samples, other paths
}

TEST(GraspScheduler, SixteenObjectsAreClearedWithoutCollisions) {
  const PlanningScene scene = testing::grid16();
  ASSERT_EQ(scene.objects.size(), 16u);
  const GraspSchedule s = scheduleGrasps(scene, clearInOrder(scene, scene.objectIds()));
  expectCompleteAndFree(s, scene);
  EXPECT_EQ(s.actions.size(), 32u);
}

TEST(GraspScheduler, SameActionsInACameraFrame) {
  // The bracing scene seen from a camera-like frame, with the robot placed where it stands in W.
  const PlanningScene world = testing::bracing();
  Eigen::Isometry3d X_CW = Eigen::Isometry3d::Identity();
  X_CW.linear() = Eigen::AngleAxisd(-2.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X_CW.translation() = Eigen::Vector3d(0.05, 0.2, 1.1);
  const Scene moved = cairn::testing::transformScene(world.meanScene(), X_CW);
  const PlanningScene camera = planningSceneFrom(moved, 0.004, "camera");
  GraspSchedulerOptions w, c;
  const HandModel hw(world.table, world.gravity, w.hands);
  c.hands.forward_C = X_CW.linear() * hw.forward_C();
  c.hands.torso_C = X_CW * hw.X_CR().translation();
  const reasoning::RemovalPlan plan = makePlan(world, {step(3, {2}), step(2)});
  const GraspSchedule sw = scheduleGrasps(world, plan, w);
  const GraspSchedule sc = scheduleGrasps(camera, plan, c);
  expectCompleteAndFree(sw, world, w);
  expectCompleteAndFree(sc, camera, c);
  EXPECT_EQ(sequence(sw), sequence(sc));
  EXPECT_TRUE(sc.X_CR.isApprox(X_CW * sw.X_CR, 1e-9));
}

TEST(GraspScheduler, BadInputIsRejectedWithAClearMessage) {
  const PlanningScene scene = testing::sideBySide();
  auto message = [&](const reasoning::RemovalPlan& plan) -> std::string {
    try {
      scheduleGrasps(scene, plan);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  reasoning::RemovalPlan empty = makePlan(scene, {});
  EXPECT_NE(message(empty).find("no steps"), std::string::npos) << message(empty);

  reasoning::RemovalPlan unknown = makePlan(scene, {step(9)});
  EXPECT_NE(message(unknown).find("object 9"), std::string::npos) << message(unknown);

  reasoning::RemovalPlan unknown_brace = makePlan(scene, {step(2, {11})});
  EXPECT_NE(message(unknown_brace).find("11"), std::string::npos) << message(unknown_brace);

  reasoning::RemovalPlan other_scene = makePlan(scene, {step(2)});
  other_scene.objects = {2, 3, 4, 5};
  EXPECT_NE(message(other_scene).find("another scene"), std::string::npos) << message(other_scene);

  reasoning::RemovalPlan twice = makePlan(scene, {step(2), step(2)});
  EXPECT_NE(message(twice).find("twice"), std::string::npos) << message(twice);

  reasoning::RemovalPlan two_braces = makePlan(scene, {step(2, {3, 4})});
  EXPECT_NE(message(two_braces).find("brace"), std::string::npos) << message(two_braces);

  reasoning::RemovalPlan self_brace = makePlan(scene, {step(2, {2})});
  EXPECT_NE(message(self_brace).find("braces the object it removes"), std::string::npos)
      << message(self_brace);

  GraspSchedulerOptions bad;
  bad.motion.planner = "NoSuchPlanner";
  EXPECT_THROW(scheduleGrasps(scene, makePlan(scene, {step(2)}), bad), InputError);
  bad = {};
  bad.lift_height = -1;
  EXPECT_THROW(scheduleGrasps(scene, makePlan(scene, {step(2)}), bad), InputError);
}

}  // namespace
}  // namespace cairn::planner
