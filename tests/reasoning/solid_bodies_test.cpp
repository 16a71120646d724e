// The scene stands only if its solid bodies do not overlap (standing.h): a sample in which two
// primitives interpenetrate deeper than the fits' errors allow does not stand, one in which
// they touch within them does; and a board lying on short blocks that are mostly hidden is
// carried by the blocks, not by the table its hidden underside would reach through them.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "cairn/reasoning/standing.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/synthetic/scene_builder.h"
#include "reasoning/rendered_fit.h"
#include "reasoning/scene_builders.h"

namespace cairn::reasoning {
namespace {

using testing::addObject;
using testing::makeBox;

SupportAnalysisOptions restAnalysis() {
  SupportAnalysisOptions a;
  a.check_rest = true;
  return a;
}

// A 10 cm cube on the table and a 10 x 10 x 4 cm slab on it whose bottom is `overlap` inside
// the cube (negative: a gap).
Scene slabOnCube(double overlap) {
  Scene s = testing::tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.05}, {0.1, 0.1, 0.1}));
  addObject(&s, 3, makeBox({0, 0, 0.12 - overlap}, {0.1, 0.1, 0.04}));
  return s;
}

TEST(SolidBodies, OverlapDeeperThanTheFitErrorsDoesNotStand) {
  const SupportAnalysisOptions a = restAnalysis();
  const double tolerance = interpenetrationTolerance(a.contact);
  EXPECT_DOUBLE_EQ(tolerance, 2.0 * a.contact.delta);

  // 3 cm deep: neither body is at rest, though each is balanced on its own.
  const SupportRelation deep = analyzeSupport(slabOnCube(0.03), a);
  EXPECT_FALSE(sceneStands(deep));
  EXPECT_EQ(objectsNotAtRest(deep), (std::vector<int>{2, 3}));
  EXPECT_TRUE(unbalancedObjects(deep).empty()) << "the overlap alone makes them not at rest";
  EXPECT_EQ(interpenetratingPairs(deep), (std::vector<std::pair<int, int>>{{2, 3}}));
  ASSERT_NE(deep.find(3), nullptr);
  EXPECT_EQ(deep.find(3)->interpenetrated, std::vector<int>{2});

  // Touching within the fits' errors (an overlap of 1.5 cm < 2 delta, a gap of 0.5 cm < delta).
  for (double overlap : {0.015, 0.0, -0.005}) {
    const SupportRelation r = analyzeSupport(slabOnCube(overlap), a);
    EXPECT_TRUE(sceneStands(r)) << "overlap " << overlap;
    EXPECT_TRUE(interpenetratingPairs(r).empty()) << "overlap " << overlap;
    EXPECT_TRUE(r.supports(2, 3)) << "overlap " << overlap;
  }
}

TEST(SolidBodies, AnExcusedObjectIsStillSolidAndAFixedOneIsAtRest) {
  // The pair's objects are not at rest even when one is excused from its own rest.
  EXPECT_EQ(objectsNotAtRest({4}, {{2, 3}}, {2, 4}), (std::vector<int>{2, 3}));
  EXPECT_TRUE(objectsNotAtRest({4}, {}, {4}).empty());
  // A braced (fixed) object is at rest; the movable one in it is not.
  SupportAnalysisOptions a = restAnalysis();
  a.fixed = {2};
  const SupportRelation r = analyzeSupport(slabOnCube(0.03), a);
  EXPECT_EQ(objectsNotAtRest(r), std::vector<int>{3});
  EXPECT_TRUE(interpenetratingPairs(r).empty());
}

// A 27.8 x 7.4 x 2.3 cm board on two 14.3 cm posts (upright cylinders, r 2.7 cm) beside a
// short cylinder, seen steeply from above (a synthetic-set scene, kitsr037): the board hides
// the posts' tops and its own underside; the posts show a few hundred points of their sides, so
// the board's hidden thickness may reach down to the table, through the posts' sampled volume
// unless the bodies are solid.
perception::ProbabilisticScene boardOnPosts(int* left, int* right, int* board) {
  synthetic::SceneBuilder b;
  b.addUprightCylinderOnTable(0.0347, 0.0526, 0.184, -0.026);
  *left = b.addUprightCylinderOnTable(0.0266, 0.1428, 0.004, 0.155);
  *right = b.addUprightCylinderOnTable(0.0266, 0.1428, -0.041, -0.118);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = Eigen::Quaterniond(0.647, 0.0, 0.0, -0.7625).normalized().toRotationMatrix();
  X_WB.translation() = Eigen::Vector3d(-0.0189, 0.0191, 0.1428 + 0.0116);
  *board = b.addBox({0.278, 0.074, 0.023}, X_WB);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << -0.99992, -0.01196, 0.00280, -0.01228, 0.97357, -0.22805, 0.0, -0.22807,
      -0.97365;
  X_WC.linear() = Eigen::Quaterniond(X_WC.linear()).normalized().toRotationMatrix();
  X_WC.translation() = Eigen::Vector3d(0.0683, 0.1865, 0.7574);
  return testing::renderAndFit(b.scene(), X_WC, 11, "board-on-posts");
}

TEST(SolidBodies, BoardOnMostlyHiddenPostsRestsOnThePosts) {
  int left = 0, right = 0, board = 0;
  const perception::ProbabilisticScene p = boardOnPosts(&left, &right, &board);
  ASSERT_EQ(p.objects.size(), 4u);
  for (const auto& o : p.objects) ASSERT_TRUE(o.fit) << o.id << ": " << o.problem;
  SupportGraphOptions o;
  o.samples = 100;
  o.seed = 5;
  o.threads = 1;
  const SupportGraph g = estimateSupportGraph(p, o);
  // Without the condition that the bodies are solid: P(table, board) 0.98, P(post, board)
  // 0.01 and 0.02 (the board's underside drawn through the posts to the table).
  EXPECT_TRUE(g.conditioned);
  EXPECT_LE(g.probability(kTableId, board), 0.5) << g.stood << " of " << g.drawn << " stood";
  EXPECT_GE(g.probability(left, board), 0.5);
  EXPECT_GE(g.probability(right, board), 0.5);
  // No kept sample has two bodies overlapping deeper than the tolerance.
  const SupportAnalysisOptions a = restAnalysis();
  for (int i = 0; i < g.samples; i += 10) {
    EXPECT_TRUE(interpenetratingPairs(analyzeSupport(g.sampleScene(i), a)).empty()) << i;
  }
  // Reproducible by seed whatever the thread count.
  o.threads = 2;
  const SupportGraph two = estimateSupportGraph(p, o);
  EXPECT_EQ(two.sample_draws, g.sample_draws);
  EXPECT_EQ(two.sample_redraws, g.sample_redraws);
  ASSERT_EQ(two.edges.size(), g.edges.size());
  for (std::size_t i = 0; i < g.edges.size(); ++i) EXPECT_EQ(two.edges[i].count, g.edges[i].count);
}

}  // namespace
}  // namespace cairn::reasoning
