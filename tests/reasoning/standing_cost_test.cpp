// The standing posterior's cost and its robust condition (issue 19): the at-rest verdicts of
// the verdicts-only analysis (SupportAnalysisOptions::rest_only) are the full analysis's; the
// fit error prior excuses an object smoothly as its pilot share of rest falls (no cliff between
// 0 and 1 of the pilot's draws); the analysis budget bounds the draws' analyses; both keep the
// graph reproducible by seed and independent of the thread count.
#include <gtest/gtest.h>

#include <numeric>

#include "cairn/core/random.h"
#include "cairn/reasoning/standing.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/reasoning/support_graph_io.h"
#include "reasoning/removal_scenes.h"
#include "reasoning/scene_builders.h"
#include "standing_excuse.h"

namespace cairn::reasoning {
namespace {

using testing::addObject;
using testing::makeBox;

// A box on the table (2), a plank (3) across two posts (4, 5) and a box (6) whose bottom is
// 1.5 cm above the table: with 1 cm of spread, 6 touches the table in a minority of the draws
// and rests in fewer, the plank tips in some.
perception::ProbabilisticScene rareRest() {
  Scene s = testing::tableScene();
  addObject(&s, 2, makeBox({-0.3, 0, 0.05}, {0.1, 0.1, 0.1}));
  addObject(&s, 4, makeBox({0.0, 0, 0.06}, {0.04, 0.04, 0.12}));
  addObject(&s, 5, makeBox({0.2, 0, 0.06}, {0.04, 0.04, 0.12}));
  addObject(&s, 3, makeBox({0.1, 0, 0.13}, {0.3, 0.08, 0.02}));
  addObject(&s, 6, makeBox({0.5, 0, 0.065}, {0.1, 0.1, 0.1}));
  return testing::nearlyCertain(s, 0.01);
}

SupportGraphOptions options(int m, double eps, double max_analyses = 0.0) {
  SupportGraphOptions o;
  o.samples = m;
  o.seed = 3;
  o.fit_error_prior = eps;
  o.max_analyses = max_analyses;
  return o;
}

TEST(StandingCost, VerdictsOnlyAnalysisGivesTheFullAnalysisVerdicts) {
  const perception::ProbabilisticScene p = rareRest();
  for (SupportMethod method : {SupportMethod::kSupportPolygon, SupportMethod::kStaticEquilibrium}) {
    SupportAnalysisOptions full;
    full.method = method;
    full.check_rest = true;
    full.report_motionless = false;
    SupportAnalysisOptions rest = full;
    rest.rest_only = true;
    int not_at_rest = 0;
    for (int i = 0; i < 40; ++i) {
      Rng rng(splitSeed(9, static_cast<std::uint64_t>(i)));
      const Scene s = p.sample(rng, true);
      const SupportRelation a = analyzeSupport(s, full);
      const SupportRelation b = analyzeSupport(s, rest);
      EXPECT_EQ(objectsNotAtRest(a), objectsNotAtRest(b)) << toString(method) << " draw " << i;
      EXPECT_TRUE(b.edges.empty());
      EXPECT_FALSE(a.edges.empty());
      not_at_rest += objectsNotAtRest(a).empty() ? 0 : 1;
    }
    EXPECT_GT(not_at_rest, 5) << "the draws must include some that do not stand";
    EXPECT_LT(not_at_rest, 40);
  }
}

TEST(StandingCost, ExcuseProbabilityFallsSmoothlyWithThePilotShareOfRest) {
  const std::vector<std::pair<int, int>> at_rest{{2, 250}, {3, 0}, {4, 1}, {5, 25}, {6, 125}};
  // eps = 0: the rule before the fit error prior (only the never-resting object, always).
  const detail::ExcuseProbabilities zero = detail::excuseProbabilities(at_rest, 250, 0.0);
  ASSERT_EQ(zero.size(), 1u);
  EXPECT_EQ(zero[0].first, 3);
  EXPECT_DOUBLE_EQ(zero[0].second, 1.0);
  const detail::ExcuseProbabilities p = detail::excuseProbabilities(at_rest, 250, 0.05);
  ASSERT_EQ(p.size(), 5u);
  EXPECT_DOUBLE_EQ(p[1].second, 1.0);                           // 0 of 250
  EXPECT_NEAR(p[2].second, 0.05 / (0.05 + 0.95 / 250), 1e-12);  // 1 of 250: 0.93, not 0
  EXPECT_GT(p[2].second, 0.9);
  EXPECT_NEAR(p[0].second, 0.05, 1e-12);  // always at rest: the prior itself
  EXPECT_GT(p[2].second, p[3].second);    // falls with the share of rest
  EXPECT_GT(p[3].second, p[4].second);
  EXPECT_GT(p[4].second, p[0].second);
  // Each draw's excuses come from streams of their own: reproducible, at the rate p.
  int excused = 0;
  const int draws = 4000;
  for (int d = 0; d < draws; ++d) {
    const std::vector<int> e = detail::excusedObjects(p, 7, d);
    EXPECT_EQ(e, detail::excusedObjects(p, 7, d));
    EXPECT_TRUE(std::is_sorted(e.begin(), e.end()));
    excused += std::count(e.begin(), e.end(), 5);
  }
  EXPECT_NEAR(static_cast<double>(excused) / draws, p[3].second, 0.03);
}

TEST(StandingCost, FitErrorPriorMovesTheAnswerOfARarelyRestingObjectSmoothly) {
  const perception::ProbabilisticScene p = rareRest();
  const SupportGraph hard = estimateSupportGraph(p, options(80, 0.0));
  ASSERT_TRUE(hard.conditioned) << ::testing::PrintToString(hard.warnings);
  EXPECT_DOUBLE_EQ(hard.probability(kTableId, 6), 1.0) << "conditioned on its rest in every sample";
  SupportGraphOptions o = options(80, 0.2);
  o.threads = 1;
  const SupportGraph one = estimateSupportGraph(p, o);
  o.threads = 2;
  const SupportGraph two = estimateSupportGraph(p, o);
  EXPECT_EQ(toJson(one, true).dump(), toJson(two, true).dump());
  ASSERT_TRUE(one.conditioned);
  // Mostly excused: its rest is then its prior's, so P(table -> 6) lies between.
  EXPECT_LT(one.probability(kTableId, 6), 0.8);
  EXPECT_GT(one.probability(kTableId, 6), 0.05);
  EXPECT_DOUBLE_EQ(one.probability(kTableId, 2), 1.0);
  const std::vector<double> w = one.sampleWeights();
  EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-12);
  EXPECT_GE(one.acceptance(), hard.acceptance()) << "an excused object rejects no draw";
  // The kept samples regenerate from their draws and redraws.
  const SupportGraph back = supportGraphFromJson(toJson(one, true));
  EXPECT_EQ(back.sampleScene(5).objects[3].primitive.state(),
            one.sampleScene(5).objects[3].primitive.state());
}

TEST(StandingCost, AnalysisBudgetBoundsTheDrawsAnalyses) {
  const perception::ProbabilisticScene p = rareRest();
  const int m = 60;
  const SupportGraph free = estimateSupportGraph(p, options(m, 0.0));
  const int free_analyses = free.drawn + free.repair_analyses;
  SupportGraphOptions o = options(m, 0.0, 2.0);
  o.threads = 2;
  const SupportGraph two = estimateSupportGraph(p, o);
  o.threads = 1;
  const SupportGraph one = estimateSupportGraph(p, o);
  EXPECT_EQ(toJson(one, true).dump(), toJson(two, true).dump());
  const int analyses = one.drawn + one.repair_analyses;
  ASSERT_GT(free_analyses, 2 * m + 9) << "the scene needs more than the budget without one";
  // The draw that reaches the budget is used whole: at most 1 + max_redraw_rounds more.
  EXPECT_GE(analyses, 2 * m);
  EXPECT_LE(analyses, 2 * m + 1 + o.max_redraw_rounds);
  ASSERT_TRUE(one.conditioned) << ::testing::PrintToString(one.warnings);
  EXPECT_LT(one.stood, m);
  EXPECT_EQ(one.samples, one.stood);
  // The samples it keeps are the free graph's first ones: draws are used in index order.
  for (int i = 0; i < one.samples; ++i) EXPECT_EQ(one.drawOf(i), free.drawOf(i)) << i;
}

}  // namespace
}  // namespace cairn::reasoning
