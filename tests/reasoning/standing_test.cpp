// The standing-scene posterior P(SUPP | cloud, at rest) (support_graph.h, standing.h): a box
// hidden behind another with only its top visible stands on the table; a post whose top is
// hidden under a plank reaches the plank; a scene in which nothing can stand warns and answers;
// the weights are a probability; the graph does not depend on the thread count and reads back.
#include <gtest/gtest.h>

#include <array>
#include <numeric>
#include <optional>

#include "cairn/core/error.h"
#include "cairn/core/random.h"
#include "cairn/reasoning/standing.h"
#include "cairn/reasoning/standing_draw.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/reasoning/support_graph_io.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/scene_builder.h"
#include "reasoning/removal_scenes.h"
#include "reasoning/rendered_fit.h"
#include "reasoning/scene_builders.h"
#include "state_alignment.h"

namespace cairn::reasoning {
namespace {

using testing::addObject;
using testing::makeBox;
using testing::makeCylinder;

// The standing posterior with m samples, or the paper's.
SupportGraphOptions graphOptions(bool standing, int m, std::uint64_t seed = 5) {
  SupportGraphOptions o;
  o.standing = standing;
  o.samples = m;
  o.seed = seed;
  return o;
}

// A box (id 3, 6 x 6 x 16 cm) behind a lower, wider box (id 2, 20 x 4 x 10 cm): from the
// camera only the back box's top and upper 9 cm are visible, its lower 7 cm are hidden (more
// than the 3 cm table snap distance), so where it ends below is open between its points and
// the table.
TEST(StandingPosterior, BoxHiddenBehindAnotherStandsOnTheTable) {
  synthetic::SceneBuilder b;
  const int front = b.addBoxOnTable({0.2, 0.04, 0.10}, 0.0, -0.05);
  const int back = b.addBoxOnTable({0.06, 0.06, 0.16}, 0.0, 0.06);
  const Eigen::Isometry3d X_WC =
      synthetic::lookAt(Eigen::Vector3d(0.0, -0.6, 0.35), Eigen::Vector3d(0.0, 0.0, 0.08));
  const perception::ProbabilisticScene fitted =
      testing::renderAndFit(b.scene(), X_WC, 7, "hidden-behind");
  ASSERT_EQ(fitted.objects.size(), 2u);
  for (const auto& o : fitted.objects) ASSERT_TRUE(o.fit) << o.id << ": " << o.problem;
  EXPECT_TRUE(fitted.objects[1].distribution.hasReach()) << "the hidden bottom ends at the table";

  const SupportGraph paper = estimateSupportGraph(fitted, graphOptions(false, 100));
  const SupportGraph rest = estimateSupportGraph(fitted, graphOptions(true, 100));
  EXPECT_GE(rest.probability(kTableId, back), 0.9)
      << "paper's P = " << paper.probability(kTableId, back) << ", " << rest.stood << " of "
      << rest.drawn << " draws stood";
  EXPECT_GE(rest.probability(kTableId, front), 0.9);
  EXPECT_LT(paper.probability(kTableId, back), 0.5) << "the case the condition is for";
  EXPECT_TRUE(rest.conditioned);
  EXPECT_EQ(rest.samples, 100);
  EXPECT_LT(rest.stood_as_drawn, rest.drawn) << "some draws float as drawn";
  EXPECT_GT(rest.redraws, 0) << "and their floating object is redrawn";
}

// Box (id 2) and post (id 3) carry a plank (id 4) at its two ends; the plank's centre of mass
// lies between them, so without the post it tips. The post's top is hidden: its distribution is
// built by the fitter's moments from a hypothesis 5 cm short of the plank whose hidden top may
// extend up to the plank (a surface beyond the snap distance).
perception::ProbabilisticScene postUnderPlank() {
  Scene s = testing::tableScene();
  addObject(&s, 2, makeBox({-0.15, 0, 0.05}, {0.1, 0.1, 0.1}));
  addObject(&s, 4, makeBox({0, 0, 0.11}, {0.4, 0.1, 0.02}));
  perception::ProbabilisticScene p = testing::nearlyCertain(s, 1e-3);
  perception::Hypothesis short_post;
  short_post.primitive = makeCylinder({0.15, 0, 0.025}, Eigen::Vector3d::UnitZ(), 0.02, 0.05);
  short_post.hidden = {perception::HiddenExtent{Eigen::Vector3d::UnitZ(), 0.05, false, true}};
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  std::array<std::optional<perception::TypeGaussian>, kPrimitiveTypeCount> g, reach;
  const int cyl = static_cast<int>(PrimitiveType::kCylinder);
  g[cyl] = perception::detail::weightedGaussian(PrimitiveType::kCylinder, {short_post}, {1.0}, up);
  reach[cyl] =
      perception::detail::weightedGaussian(PrimitiveType::kCylinder, {short_post}, {1.0}, up, true);
  perception::ObjectDistribution post;
  post.id = 3;
  post.point_count = 300;
  post.fit = true;
  post.distribution = perception::PrimitiveDistribution({0.0, 1.0, 0.0}, g, reach);
  post.best = short_post.primitive;
  p.objects.insert(p.objects.begin() + 1, post);
  return p;
}

TEST(StandingPosterior, PostUnderAPlankReachesThePlank) {
  const perception::ProbabilisticScene p = postUnderPlank();
  const SupportGraph paper = estimateSupportGraph(p, graphOptions(false, 100));
  const SupportGraph rest = estimateSupportGraph(p, graphOptions(true, 100));
  EXPECT_GE(rest.probability(3, 4), 0.9) << rest.stood << " of " << rest.drawn << " stood";
  EXPECT_GE(rest.probability(2, 4), 0.9);
  EXPECT_LT(paper.probability(3, 4), 0.5);
  // The kept samples do stand, and in each the post reaches the plank.
  SupportAnalysisOptions analysis;
  analysis.check_rest = true;
  for (int i = 0; i < rest.samples; i += 10) {
    const Scene s = rest.sampleScene(i);
    EXPECT_TRUE(sceneStands(analyzeSupport(s, analysis))) << "sample " << i;
    const Cylinder* c = s.objects[1].primitive.cylinder();
    ASSERT_NE(c, nullptr);
    EXPECT_GT(c->center.z() + 0.5 * c->height, 0.09) << "sample " << i;
  }
}

bool hasWarning(const SupportGraph& g, const std::string& text) {
  for (const auto& w : g.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

// Two boxes in the air, 20 cm above the table, one leaning on the other's side: no object is
// at rest in any draw, so there is nothing to condition on.
TEST(StandingPosterior, NoStandingSampleWarnsAndAnswersUnconditioned) {
  Scene s = testing::tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.25}, {0.1, 0.1, 0.1}));
  addObject(&s, 3, makeBox({0.1, 0, 0.25}, {0.1, 0.1, 0.1}));
  const perception::ProbabilisticScene p = testing::nearlyCertain(s, 1e-3);
  SupportGraphOptions o = graphOptions(true, 20);
  const SupportGraph g = estimateSupportGraph(p, o);
  EXPECT_FALSE(g.conditioned);
  EXPECT_EQ(g.stood, 20) << "every draw stands once no object is left to condition on";
  EXPECT_EQ(g.samples, 20);
  EXPECT_TRUE(hasWarning(g, "NOT conditioned")) << ::testing::PrintToString(g.warnings);
  // The paper's answer over draws 0 .. 19.
  SupportGraphOptions paper_options = graphOptions(false, 20);
  const SupportGraph paper = estimateSupportGraph(p, paper_options);
  EXPECT_EQ(toJson(g, true)["edges"].dump(), toJson(paper, true)["edges"].dump());
  EXPECT_DOUBLE_EQ(g.probability(kTableId, 2), 0.0);
  EXPECT_DOUBLE_EQ(g.effectiveSampleSize(), 20.0);
  for (const auto& e : g.edges) EXPECT_TRUE(std::isfinite(e.probability));
  EXPECT_EQ(g.sampleScene(3).objects[0].primitive.state(),
            paper.sampleScene(3).objects[0].primitive.state());
}

// One box on the table and one in the air: the floating one is at rest in no draw and is left
// out of the condition (with a warning); the rest is conditioned.
TEST(StandingPosterior, AnObjectThatCanNeverRestIsLeftOutOfTheCondition) {
  Scene s = testing::tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.05}, {0.1, 0.1, 0.1}));
  addObject(&s, 3, makeBox({0.3, 0, 0.25}, {0.1, 0.1, 0.1}));
  const SupportGraph g =
      estimateSupportGraph(testing::nearlyCertain(s, 1e-3), graphOptions(true, 20));
  EXPECT_TRUE(g.conditioned);
  EXPECT_EQ(g.samples, 20);
  EXPECT_TRUE(hasWarning(g, "left out of the condition")) << ::testing::PrintToString(g.warnings);
  EXPECT_DOUBLE_EQ(g.probability(kTableId, 2), 1.0);
}

TEST(StandingPosterior, WeightsSumToOneAndGiveTheProbabilities) {
  const SupportGraph g = estimateSupportGraph(postUnderPlank(), graphOptions(true, 60));
  const std::vector<double> w = g.sampleWeights();
  ASSERT_EQ(static_cast<int>(w.size()), g.samples);
  EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-12);
  for (std::size_t k = 0; k < g.edges.size(); ++k) {
    double p = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      for (std::uint32_t e : g.sample_edges[i]) p += e == k ? w[i] : 0.0;
    }
    EXPECT_NEAR(p, g.edges[k].probability, 1e-12) << "edge " << k;
  }
  EXPECT_NEAR(g.acceptance(), static_cast<double>(g.stood) / g.drawn, 1e-15);
  // As drawn about half the posts fall short of the plank; redrawn, they reach it.
  EXPECT_GT(g.stood_as_drawn, 0.2 * g.drawn);
  EXPECT_LT(g.stood_as_drawn, 0.9 * g.drawn);
  EXPECT_GT(g.acceptance(), 0.9);
  EXPECT_GE(g.redraws, 2 * (g.drawn - g.stood_as_drawn))
      << "the tipping plank and the post under it, in every draw that did not stand";
}

TEST(StandingPosterior, SameSeedSameGraphOnOneAndTwoThreadsAndJsonRoundTrip) {
  const perception::ProbabilisticScene p = postUnderPlank();
  SupportGraphOptions o = graphOptions(true, 50, 17);
  o.threads = 1;
  const SupportGraph one = estimateSupportGraph(p, o);
  o.threads = 2;
  const SupportGraph two = estimateSupportGraph(p, o);
  EXPECT_EQ(toJson(one, true).dump(), toJson(two, true).dump());
  ASSERT_FALSE(one.sample_redraws.empty()) << "some samples have a redrawn post";
  // Rejecting whole draws (no redraws) needs more than one round of draws; also independent
  // of the thread count.
  o.max_redraw_rounds = 0;
  const SupportGraph whole_two = estimateSupportGraph(p, o);
  o.threads = 1;
  const SupportGraph whole_one = estimateSupportGraph(p, o);
  EXPECT_EQ(toJson(whole_one, true).dump(), toJson(whole_two, true).dump());
  EXPECT_GT(whole_one.drawn, whole_one.samples) << "more than one round of draws";
  EXPECT_TRUE(whole_one.sample_redraws.empty());

  const SupportGraph back = supportGraphFromJson(toJson(one, true));
  EXPECT_TRUE(back.standing);
  EXPECT_EQ(back.sample_draws, one.sample_draws);
  EXPECT_EQ(back.sample_redraws, one.sample_redraws);
  EXPECT_EQ(back.stood_as_drawn, one.stood_as_drawn);
  EXPECT_EQ(back.redraws, one.redraws);
  EXPECT_EQ(back.drawn, one.drawn);
  EXPECT_EQ(back.stood, one.stood);
  EXPECT_EQ(back.methodName(), "prob-rest");
  for (int i = 0; i < one.samples; ++i) {
    EXPECT_EQ(back.sampleScene(i).objects[1].primitive.state(),
              one.sampleScene(i).objects[1].primitive.state());
  }
  // Malformed redraws are refused with the field named.
  nlohmann::json bad = toJson(one, true);
  bad["sample_redraws"][0] = nlohmann::json::array({nlohmann::json::array({99, 1})});
  EXPECT_THROW(supportGraphFromJson(bad), InputError) << "unknown object";
  bad["sample_redraws"][0] = nlohmann::json::array({nlohmann::json::array({3, 0})});
  EXPECT_THROW(supportGraphFromJson(bad), InputError) << "attempt 0";
  bad["sample_redraws"].erase(0);
  EXPECT_THROW(supportGraphFromJson(bad), InputError) << "one entry per sample";
  // A graph written before the standing posterior (no "standing") reads as the paper's.
  nlohmann::json old = toJson(estimateSupportGraph(p, graphOptions(false, 10)), true);
  ASSERT_FALSE(old.contains("standing"));
  const SupportGraph paper = supportGraphFromJson(old);
  EXPECT_FALSE(paper.standing);
  EXPECT_TRUE(paper.sample_draws.empty());
  EXPECT_EQ(paper.methodName(), "prob");
}

// Eight boxes 20 cm apart, each seen only from its top 4 cm: its bottom is hidden down to the
// table, 6 cm below (beyond the snap distance), so it reaches the table in the reach
// alternative and floats (touching nothing) in nearly every other draw. Each box is at rest in
// about half the draws, all eight in about 1 of 256: rejecting whole draws finds too few, the
// per-object redraws condition every box.
perception::ProbabilisticScene eightHiddenBottoms() {
  Scene s = testing::tableScene();
  perception::ProbabilisticScene p = testing::nearlyCertain(s, 1e-3);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const int box = static_cast<int>(PrimitiveType::kBox);
  for (int k = 0; k < 8; ++k) {
    perception::Hypothesis top;
    top.primitive = makeBox({0.2 * (k % 4), 0.2 * (k / 4), 0.08}, {0.06, 0.06, 0.04});
    top.hidden = {perception::HiddenExtent{-up, 0.06, false, true}};
    std::array<std::optional<perception::TypeGaussian>, kPrimitiveTypeCount> g, reach;
    g[box] = perception::detail::weightedGaussian(PrimitiveType::kBox, {top}, {1.0}, up);
    reach[box] = perception::detail::weightedGaussian(PrimitiveType::kBox, {top}, {1.0}, up, true);
    perception::ObjectDistribution o;
    o.id = 2 + k;
    o.point_count = 300;
    o.fit = true;
    o.distribution = perception::PrimitiveDistribution({1.0, 0.0, 0.0}, g, reach);
    o.best = top.primitive;
    p.objects.push_back(o);
  }
  return p;
}

TEST(StandingPosterior, PerObjectRedrawsConditionWhereWholeDrawsRarelyStand) {
  const perception::ProbabilisticScene p = eightHiddenBottoms();
  SupportGraphOptions o = graphOptions(true, 40);
  const SupportGraph rest = estimateSupportGraph(p, o);
  EXPECT_TRUE(rest.conditioned) << ::testing::PrintToString(rest.warnings);
  EXPECT_EQ(rest.samples, 40);
  EXPECT_LT(rest.stood_as_drawn, 4) << "almost no draw stands as drawn";
  for (int id = 2; id < 10; ++id) EXPECT_DOUBLE_EQ(rest.probability(kTableId, id), 1.0) << id;
  // Each kept sample stands as regenerated from its draw and redraws.
  SupportAnalysisOptions analysis;
  analysis.check_rest = true;
  for (int i = 0; i < rest.samples; i += 7) {
    EXPECT_TRUE(sceneStands(analyzeSupport(rest.sampleScene(i), analysis))) << "sample " << i;
  }
  o.max_redraw_rounds = 0;
  const SupportGraph whole = estimateSupportGraph(p, o);
  EXPECT_FALSE(whole.conditioned) << "too few whole draws stand";
  EXPECT_LT(whole.probability(kTableId, 2), 0.9);
}

TEST(StandingDraw, RedrawsReplaceOnlyTheirObjectAndBadRedrawsThrow) {
  const perception::ProbabilisticScene p = eightHiddenBottoms();
  const Scene base = standingDraw(p, 3, 11, {});
  Rng rng(splitSeed(3, 11));
  EXPECT_EQ(base.objects[4].primitive.state(), p.sample(rng, true).objects[4].primitive.state());
  const Scene redrawn = standingDraw(p, 3, 11, {{4, 1}, {7, 2}});
  ASSERT_EQ(redrawn.objects.size(), base.objects.size());
  for (std::size_t k = 0; k < base.objects.size(); ++k) {
    const bool changed = base.objects[k].id == 4 || base.objects[k].id == 7;
    EXPECT_EQ(base.objects[k].primitive.state() != redrawn.objects[k].primitive.state(), changed)
        << "object " << base.objects[k].id;
  }
  EXPECT_NE(standingDraw(p, 3, 11, {{4, 2}}).objects[2].primitive.state(),
            redrawn.objects[2].primitive.state())
      << "another attempt, another state";
  EXPECT_THROW(standingDraw(p, 3, 11, {{99, 1}}), InputError);
  EXPECT_THROW(standingDraw(p, 3, 11, {{4, 0}}), InputError);
  EXPECT_THROW(standingDraw(p, 3, 11, {{4, 1}, {4, 2}}), InputError);
}

}  // namespace
}  // namespace cairn::reasoning
