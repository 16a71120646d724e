#include "cairn/reasoning/removal_plan.h"

#include <gtest/gtest.h>

#include <string>

#include "cairn/core/error.h"

namespace cairn::reasoning {
namespace {

RemovalPlan examplePlan() {
  RemovalPlan plan;
  plan.task = RemovalTask::retrieve(4);
  plan.objects = {2, 3, 4};
  plan.epsilon = 0.05;
  plan.hands = 2;
  plan.samples = 1000;
  plan.seed = 0xFFFFFFFFFFFFFFF0ull;  // above INT64_MAX: must survive as unsigned
  plan.model = "equilibrium";
  plan.search = "best-first";
  plan.optimal = false;
  RemovalStep a;
  a.remove = 4;
  a.brace = {3};
  a.risk = 0.001;
  a.safe = true;
  a.reason = "brace 3: without it 3 would move (p = 0.93)";
  a.would_move = {3, 2};
  a.would_move_probability = {0.93, 0.25};
  a.at_risk = {2};
  a.at_risk_probability = {0.001};
  RemovalStep b;
  b.remove = 3;
  b.release = {};
  b.risk = 0.5;
  b.safe = false;
  b.reason = "unsafe";
  plan.steps = {a, b};
  plan.complete = false;
  plan.held_at_end = {3};
  plan.release_risk = 0.75;
  return plan;
}

TEST(RemovalPlanTest, JsonRoundTripKeepsEveryField) {
  const RemovalPlan p = examplePlan();
  const RemovalPlan r = removalPlanFromJson(nlohmann::json::parse(toJson(p).dump()));
  EXPECT_EQ(r.task.kind, RemovalTask::Kind::kRetrieve);
  EXPECT_EQ(r.task.target, 4);
  EXPECT_EQ(r.objects, p.objects);
  EXPECT_DOUBLE_EQ(r.epsilon, 0.05);
  EXPECT_EQ(r.hands, 2);
  EXPECT_EQ(r.samples, 1000);
  EXPECT_EQ(r.seed, p.seed);
  EXPECT_EQ(r.model, "equilibrium");
  EXPECT_EQ(r.search, "best-first");
  EXPECT_FALSE(r.optimal);
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.held_at_end, std::vector<int>{3});
  EXPECT_DOUBLE_EQ(r.release_risk, 0.75);
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_EQ(r.steps[0].remove, 4);
  EXPECT_EQ(r.steps[0].brace, std::vector<int>{3});
  EXPECT_DOUBLE_EQ(r.steps[0].risk, 0.001);
  EXPECT_TRUE(r.steps[0].safe);
  EXPECT_EQ(r.steps[0].reason, p.steps[0].reason);
  EXPECT_EQ(r.steps[0].would_move, p.steps[0].would_move);
  EXPECT_EQ(r.steps[0].would_move_probability, p.steps[0].would_move_probability);
  EXPECT_EQ(r.steps[0].at_risk, p.steps[0].at_risk);
  EXPECT_FALSE(r.steps[1].safe);
  EXPECT_DOUBLE_EQ(r.steps[1].risk, 0.5);
  EXPECT_DOUBLE_EQ(r.totalRisk(), 0.501);
  EXPECT_DOUBLE_EQ(r.maxRisk(), 0.5);
  EXPECT_EQ(toJson(r), toJson(p));
}

TEST(RemovalPlanTest, MinimalDocumentReads) {
  const RemovalPlan r = removalPlanFromJson(nlohmann::json::parse(
      R"({"format": "cairn-removal-plan/1", "task": {"kind": "clear"},
          "steps": [{"remove": 2, "brace": [], "risk": 0, "safe": true}], "complete": true})"));
  EXPECT_EQ(r.task.kind, RemovalTask::Kind::kClear);
  ASSERT_EQ(r.steps.size(), 1u);
  EXPECT_EQ(r.steps[0].remove, 2);
  EXPECT_TRUE(r.complete);
}

TEST(RemovalPlanTest, MalformedDocumentsNameTheProblem) {
  auto expectError = [](const std::string& text, const char* needle) {
    try {
      removalPlanFromJson(nlohmann::json::parse(text));
      ADD_FAILURE() << "no error for " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const std::string head = R"({"format": "cairn-removal-plan/1", "task": {"kind": "clear"}, )";
  expectError(R"({"format": "other/1"})", "format");
  expectError(head + R"("complete": true})", "steps");
  expectError(head + R"("steps": []})", "complete");
  expectError(R"({"format": "cairn-removal-plan/1", "task": {"kind": "retrieve"}, "steps": [],
                  "complete": true})",
              "target");
  expectError(R"({"format": "cairn-removal-plan/1", "task": {"kind": "grab"}, "steps": [],
                  "complete": true})",
              "kind");
  expectError(head + R"("steps": [{"remove": 2, "brace": [], "risk": 1.5, "safe": true}],
                  "complete": true})",
              "steps[0].risk");
  expectError(head + R"("steps": [{"remove": 2, "brace": [3], "risk": 0, "safe": "yes"}],
                  "complete": true})",
              "steps[0].safe");
  expectError(head + R"("steps": [{"brace": [], "risk": 0, "safe": true}], "complete": true})",
              "remove");
  expectError(head + R"("steps": [{"remove": 2, "brace": [2], "risk": 0, "safe": true}],
                  "complete": true})",
              "braces the object it removes");
  expectError(head + R"("hands": 1, "steps": [{"remove": 2, "brace": [3], "risk": 0,
                  "safe": true}], "complete": true})",
              "hand(s) can brace");
  expectError(head + R"("hands": 0, "steps": [], "complete": true})", "hands");
  expectError(head + R"("steps": [{"remove": 2, "brace": [], "risk": 0, "safe": true,
                  "would_move": [3], "would_move_probability": [0.5, 0.2]}], "complete": true})",
              "length");
}

}  // namespace
}  // namespace cairn::reasoning
