#include "cairn/eval/support_metrics.h"

#include <gtest/gtest.h>

#include <fstream>

#include "cairn/core/error.h"
#include "cairn/core/scene.h"

namespace cairn::eval {
namespace {

SceneSupportTruth stack() {
  // table -> 2 -> 3, and 4 on the table.
  SceneSupportTruth t;
  t.name = "stack";
  t.category = "stacked boxes";
  t.objects = {2, 3, 4};
  t.support = {{kTableId, 2}, {2, 3}, {kTableId, 4}};
  return t;
}

TEST(SupportMetricsTest, PerfectHypothesisScoresOne) {
  const SceneScore s = scoreScene(stack(), {{{kTableId, 2}, 1.0}, {{2, 3}, 1.0}, {{kTableId, 4}, 1.0}});
  // Candidate pairs: supporters {table, 2, 3, 4} x supported {2, 3, 4} minus self pairs = 9.
  EXPECT_EQ(s.all.pairs(), 9);
  EXPECT_EQ(s.no_table.pairs(), 6);
  EXPECT_DOUBLE_EQ(s.all.f1(), 1.0);
  EXPECT_DOUBLE_EQ(s.all.brier(), 0.0);
  EXPECT_DOUBLE_EQ(s.no_table.recall(), 1.0);
  EXPECT_EQ(s.no_table.truthEdges(), 1);
}

TEST(SupportMetricsTest, CountsAsDefinedInTheDatasetReadme) {
  // One wrong edge (3 supports 2), one missed (table->4), probabilities 0.7 and 0.2 elsewhere.
  const SceneScore s = scoreScene(stack(), {{{kTableId, 2}, 0.7}, {{2, 3}, 0.9},
                                            {{3, 2}, 0.6}, {{kTableId, 4}, 0.2}});
  EXPECT_EQ(s.all.hypothesisEdges(), 3);
  EXPECT_EQ(s.all.truePositives(), 2);
  EXPECT_DOUBLE_EQ(s.all.precision(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.all.recall(), 2.0 / 3.0);
  const double brier = (0.3 * 0.3 + 0.1 * 0.1 + 0.6 * 0.6 + 0.8 * 0.8) / 9.0;
  EXPECT_NEAR(s.all.brier(), brier, 1e-12);
  EXPECT_NEAR(s.no_table.brier(), (0.1 * 0.1 + 0.6 * 0.6) / 6.0, 1e-12);
}

TEST(SupportMetricsTest, ExpectedCalibrationError) {
  SupportScore score;
  // Bin [0.9, 1.0): p = 0.95 four times, three true: |0.95 - 0.75| weighted 4/8.
  for (int i = 0; i < 4; ++i) score.addPair(0.95, i < 3);
  // Bin [0.0, 0.1): p = 0.05 four times, none true: |0.05 - 0| weighted 4/8.
  for (int i = 0; i < 4; ++i) score.addPair(0.05, false);
  EXPECT_NEAR(score.ece(), 0.5 * 0.2 + 0.5 * 0.05, 1e-12);
}

TEST(SupportMetricsTest, MergeIsMicroAveraging) {
  SupportScore a, b, both;
  a.addPair(1.0, true);
  a.addPair(1.0, false);
  b.addPair(0.0, true);
  for (auto [p, t] : {std::pair{1.0, true}, {1.0, false}, {0.0, true}}) both.addPair(p, t);
  a.merge(b);
  EXPECT_DOUBLE_EQ(a.f1(), both.f1());
  EXPECT_DOUBLE_EQ(a.brier(), both.brier());
}

TEST(SupportGroundTruthTest, ReadsTheDatasetFormatAndRejectsBadEdges) {
  const auto j = nlohmann::json::parse(R"({"format": "support-ground-truth/1", "scenes": {
      "s1": {"category": "stacked boxes", "objects": [2, 3], "support": [["table", 2], [2, 3]],
             "confidence": "certain"}}})");
  const SupportGroundTruth t = supportGroundTruthFromJson(j);
  ASSERT_EQ(t.scenes.count("s1"), 1u);
  EXPECT_EQ(t.scenes.at("s1").support.front(), std::make_pair(kTableId, 2));
  const SupportGroundTruth back = supportGroundTruthFromJson(toJson(t));
  EXPECT_EQ(back.scenes.at("s1").support, t.scenes.at("s1").support);

  auto bad = j;
  bad["scenes"]["s1"]["support"].push_back({3, 9});
  EXPECT_THROW(supportGroundTruthFromJson(bad), InputError);
  bad = j;
  bad["scenes"]["s1"]["support"].push_back({2, "table"});
  EXPECT_THROW(supportGroundTruthFromJson(bad), InputError);
  bad = j;
  bad["format"] = "other";
  EXPECT_THROW(supportGroundTruthFromJson(bad), InputError);
}

TEST(SupportGroundTruthTest, ReadsTheSharedDataset) {
  const std::string path = std::string(CAIRN_SHARED_DIR) + "/datasets/mosd/support.json";
  std::ifstream in(path);
  if (!in) GTEST_SKIP() << "shared dataset not present at " << path;
  const SupportGroundTruth t = supportGroundTruthFromJson(nlohmann::json::parse(in));
  EXPECT_EQ(t.scenes.size(), 62u);
}

}  // namespace
}  // namespace cairn::eval
