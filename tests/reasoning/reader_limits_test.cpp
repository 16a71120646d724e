// The readers of support graphs, removal plans and grasp schedules check every cross-reference
// and read ids without narrowing: a graph whose objects are not its scene's, p contradicting
// count or the sample edges, plan ids outside the scene, a clear plan that leaves an object,
// ids of 2^32 + 4, steps of 2^40 and -m beyond the limit are refused with InputError.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "cairn/core/error.h"
#include "cairn/core/limits.h"
#include "cairn/planner/grasp_schedule.h"
#include "cairn/reasoning/removal_plan.h"
#include "cairn/reasoning/removal_plan_objects.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/reasoning/support_graph_io.h"
#include "checker/checker_scenes.h"

namespace cairn::reasoning {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// The stack scene's graph (objects 2, 3, 4) with per-sample edges, as JSON.
const nlohmann::json& stackGraphJson() {
  static const nlohmann::json j = [] {
    SupportGraphOptions o;
    o.samples = 12;
    o.seed = 3;
    o.threads = 1;
    return toJson(estimateSupportGraph(checker::testing::stackScene(), o), true);
  }();
  return j;
}

TEST(SupportGraphReaderTest, ObjectsMustBeTheScenesFittedObjects) {
  nlohmann::json j = stackGraphJson();
  ASSERT_NO_THROW(supportGraphFromJson(j));
  j["objects"] = nlohmann::json::array();  // the "objects: []" graph check-plan called SAFE
  j["edges"] = nlohmann::json::array();
  j.erase("sample_edges");
  const std::string e = errorOf([&] { supportGraphFromJson(j); });
  EXPECT_NE(e.find("support graph objects (none) are not its scene's fitted objects (2,3,4)"),
            std::string::npos)
      << e;
  nlohmann::json k = stackGraphJson();
  k["objects"].push_back(999);
  EXPECT_NE(errorOf([&] { supportGraphFromJson(k); }).find("(2,3,4,999)"), std::string::npos);
}

TEST(SupportGraphReaderTest, ProbabilityCountAndSampleEdgesAgree) {
  nlohmann::json j = stackGraphJson();
  ASSERT_FALSE(j["edges"].empty());
  nlohmann::json p = j;
  p["edges"][0]["p"] = 0.5 * p["edges"][0]["p"].get<double>();
  EXPECT_NE(errorOf([&] { supportGraphFromJson(p); }).find("contradicts its count"),
            std::string::npos);
  nlohmann::json c = j;
  const int count = c["edges"][0]["count"].get<int>();
  ASSERT_GT(count, 1);
  c["edges"][0]["count"] = count - 1;
  const int analysed = 12 - c.value("failed_samples", 0);
  c["edges"][0]["p"] = double(count - 1) / analysed;  // consistent with count, not the samples
  const std::string e = errorOf([&] { supportGraphFromJson(c); });
  EXPECT_NE(e.find("of its sample_edges have it"), std::string::npos) << e;
  nlohmann::json m = j;
  m["samples"] = limits::kMaxSamples + 1;
  EXPECT_NE(errorOf([&] { supportGraphFromJson(m); }).find("samples is out of range"),
            std::string::npos);
}

TEST(SupportGraphOptionsTest, SamplesAreBounded) {
  SupportGraphOptions o;
  o.samples = 2147483647;
  std::string why;
  EXPECT_FALSE(o.isValid(&why));
  EXPECT_NE(why.find("cairn::limits::kMaxSamples"), std::string::npos) << why;
}

RemovalPlan stackPlan() {
  const perception::ProbabilisticScene s = checker::testing::stackScene();
  using checker::testing::removalStep;
  return checker::testing::plan(s, RemovalTask::clear(),
                                {removalStep(3), removalStep(2), removalStep(4)});
}

TEST(RemovalPlanReaderTest, IdsAreReadWithoutNarrowing) {
  nlohmann::json j = toJson(stackPlan());
  ASSERT_NO_THROW(removalPlanFromJson(j));
  j["steps"][0]["remove"] = 4294967300ull;  // was read as 4
  const std::string e = errorOf([&] { removalPlanFromJson(j); });
  EXPECT_NE(e.find("steps[0].remove = 4294967300 is outside [2, 2147483647]"), std::string::npos)
      << e;
  nlohmann::json h = toJson(stackPlan());
  h["hands"] = 4294967298ull;
  EXPECT_NE(errorOf([&] { removalPlanFromJson(h); }).find("hands = 4294967298"),
            std::string::npos);
}

TEST(RemovalPlanObjectsTest, PlanMustFitTheScene) {
  const std::vector<int> objects = {2, 3, 4};
  EXPECT_NO_THROW(checkPlanObjects(stackPlan(), objects));
  RemovalPlan missing = stackPlan();
  missing.steps.pop_back();  // "complete" clear plan that leaves object 4
  EXPECT_NE(errorOf([&] { checkPlanObjects(missing, objects); })
                .find("does not remove object(s) 4"),
            std::string::npos);
  RemovalPlan foreign = stackPlan();
  foreign.objects = {};
  foreign.steps[0].remove = 999;
  EXPECT_NE(errorOf([&] { checkPlanObjects(foreign, objects); })
                .find("steps[0].remove: object 999 is not an object of the scene"),
            std::string::npos);
  RemovalPlan retrieve = stackPlan();
  retrieve.task = RemovalTask::retrieve(7);
  EXPECT_NE(errorOf([&] { checkPlanObjects(retrieve, objects); }).find("task.target: object 7"),
            std::string::npos);
  RemovalPlan twice = stackPlan();
  twice.objects = {};
  twice.steps[2].remove = 3;
  EXPECT_NE(errorOf([&] { checkPlanObjects(twice, objects); }).find("removed in an earlier step"),
            std::string::npos);
  RemovalPlan other = stackPlan();
  other.objects = {2, 3, 5};
  EXPECT_NE(errorOf([&] { checkPlanObjects(other, objects); }).find("are not the scene's objects"),
            std::string::npos);
}

TEST(GraspScheduleReaderTest, IdsAndStepsAreReadWithoutNarrowing) {
  planner::GraspSchedule s;
  planner::GraspAction a;
  a.step = 0;
  a.object_id = 3;
  a.planned = true;
  a.path = {Eigen::Isometry3d::Identity()};
  s.actions.push_back(a);
  s.objects = {2, 3};
  const nlohmann::json good = planner::toJson(s);
  ASSERT_NO_THROW(planner::graspScheduleFromJson(good));
  nlohmann::json big_step = good;
  big_step["actions"][0]["step"] = 1ull << 40;  // was accepted
  EXPECT_NE(errorOf([&] { planner::graspScheduleFromJson(big_step); })
                .find("actions[0].step = 1099511627776 is outside [0, 100000]"),
            std::string::npos);
  nlohmann::json big_id = good;
  big_id["actions"][0]["object"] = 4294967299ull;  // was read as 3
  EXPECT_NE(errorOf([&] { planner::graspScheduleFromJson(big_id); }).find("4294967299"),
            std::string::npos);
  nlohmann::json seed = good;
  seed["seed"] = -1;
  EXPECT_NE(errorOf([&] { planner::graspScheduleFromJson(seed); }).find("seed = -1"),
            std::string::npos);
}

}  // namespace
}  // namespace cairn::reasoning
