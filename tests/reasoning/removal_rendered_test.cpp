// The paper's Fig. 5 end to end from a synthetic Kinect cloud (the perception issue's test
// renderer): render the scene, fit it with the modified RANSAC, estimate the probabilistic
// support graph and plan. Retrieving the can needs the overhanging board braced; with one hand
// the plan says it cannot be done safely.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "cairn/reasoning/removal_planner.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/synthetic/camera.h"
#include "reasoning/removal_scenes.h"
#include "reasoning/rendered_fit.h"

namespace cairn::reasoning {
namespace {

std::string describe(const RemovalPlan& plan) {
  std::string s;
  for (const auto& step : plan.steps) {
    s += "remove " + std::to_string(step.remove);
    for (int b : step.brace) s += " brace " + std::to_string(b);
    s += " risk " + std::to_string(step.risk) + (step.safe ? "" : " UNSAFE") + " (" + step.reason +
         ")\n";
  }
  return s + (plan.complete ? "complete" : "incomplete");
}

// Fig. 5 rendered from the front-left and above (the board's overhang and the can in view),
// fitted and turned into a support graph with m samples.
SupportGraph renderedFig5Graph(const testing::Fig5& f, int m) {
  const Eigen::Isometry3d X_WC =
      synthetic::lookAt(Eigen::Vector3d(0.25, -0.7, 0.6), Eigen::Vector3d(0.05, 0.0, 0.1));
  const perception::ProbabilisticScene fitted = testing::renderAndFit(f.scene, X_WC, 11, "fig5");
  for (const auto& o : fitted.objects) EXPECT_TRUE(o.fit) << "object " << o.id << ": " << o.problem;
  SupportGraphOptions options;
  options.samples = m;
  options.seed = 5;
  return estimateSupportGraph(fitted, options);
}

TEST(RemovalRenderedTest, Fig5FromAKinectCloudBracesTheBoardAndOneHandCannot) {
  const testing::Fig5 f = testing::fig5();
  const SupportGraph graph = renderedFig5Graph(f, 100);
  ASSERT_EQ(graph.objects, (std::vector<int>{f.support, f.board, f.can}));
  EXPECT_GT(graph.probability(f.support, f.board), 0.9);
  EXPECT_GT(graph.probability(f.board, f.can), 0.9);

  const RemovalPlan plan = planRemoval(graph, RemovalTask::retrieve(f.can));
  SCOPED_TRACE(describe(plan));
  ASSERT_TRUE(plan.complete);
  ASSERT_EQ(plan.steps.size(), 1u);
  EXPECT_EQ(plan.steps[0].remove, f.can);
  EXPECT_EQ(plan.steps[0].brace, std::vector<int>{f.board});
  EXPECT_LE(plan.steps[0].risk, RemovalPlannerOptions{}.epsilon);

  RemovalPlannerOptions one;
  one.hands = 1;
  const RemovalPlan single = planRemoval(graph, RemovalTask::retrieve(f.can), one);
  SCOPED_TRACE(describe(single));
  EXPECT_FALSE(single.complete);
  ASSERT_FALSE(single.steps.empty());
  EXPECT_FALSE(single.steps.back().safe);
  EXPECT_TRUE(single.steps.back().brace.empty());
  EXPECT_GT(single.steps.back().risk, one.epsilon);
}

}  // namespace
}  // namespace cairn::reasoning
