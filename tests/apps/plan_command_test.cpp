// `cairn plan` end to end on support graphs of the paper's Fig. 5 scene: exit codes (0 complete,
// 1 no safe plan, 2 bad input), the printed steps and the JSON plan read back.
#include "apps/cli_fixture.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cairn/core/json.h"
#include "cairn/reasoning/removal_plan.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/reasoning/support_graph_io.h"
#include "reasoning/removal_scenes.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;

using testing::readFile;

class PlanCommandTest : public testing::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    if (IsSkipped()) return;
    // The Fig. 5 scene as a probabilistic scene, its support graph with and without samples.
    fig_ = testing::fig5();
    const perception::ProbabilisticScene scene = testing::nearlyCertain(fig_.scene, 1e-4);
    reasoning::SupportGraphOptions options;
    options.samples = 30;
    options.seed = 3;
    const reasoning::SupportGraph graph = reasoning::estimateSupportGraph(scene, options);
    write("graph.json", toJson(graph, /*include_samples=*/true));
    write("graph_no_samples.json", toJson(graph, false));
    write("scene.json", toJson(scene));
    perception::ProbabilisticScene empty = scene;
    empty.objects.clear();
    write("empty.json", toJson(empty));
  }

  int run(const std::string& args) { return CliTest::run("plan " + args); }
  reasoning::RemovalPlan plan(const std::string& name) const {
    return reasoning::removalPlanFromJson(nlohmann::json::parse(readFile(root_ / name)));
  }

  testing::Fig5 fig_;
};

TEST_F(PlanCommandTest, RetrievingTheCanBracesTheBoard) {
  ASSERT_EQ(run(path("graph.json") + " --target " + std::to_string(fig_.can) + " --json " +
                path("plan.json")),
            0)
      << err();
  const reasoning::RemovalPlan p = plan("plan.json");
  ASSERT_EQ(p.steps.size(), 1u);
  EXPECT_EQ(p.steps[0].remove, fig_.can);
  EXPECT_EQ(p.steps[0].brace, std::vector<int>{fig_.board});
  EXPECT_TRUE(p.complete);
  EXPECT_EQ(p.samples, 30);
  EXPECT_EQ(p.seed, 3u);
  EXPECT_NE(out().find("brace " + std::to_string(fig_.board)), std::string::npos) << out();
}

TEST_F(PlanCommandTest, OneHandCannotDoItSafely) {
  EXPECT_EQ(run(path("graph.json") + " --hands 1 --target " + std::to_string(fig_.can) +
                " --json " + path("plan.json")),
            1)
      << err();
  const reasoning::RemovalPlan p = plan("plan.json");
  EXPECT_FALSE(p.complete);
  ASSERT_FALSE(p.steps.empty());
  EXPECT_FALSE(p.steps.back().safe);
  EXPECT_NE(out().find("NOT complete"), std::string::npos) << out();
}

TEST_F(PlanCommandTest, ClearFromAProbabilisticSceneWithTheEquilibriumModelVerified) {
  ASSERT_EQ(run(path("scene.json") + " -m 20 --model equilibrium --verify --json " +
                path("plan.json")),
            0)
      << err() << out();
  const reasoning::RemovalPlan p = plan("plan.json");
  EXPECT_TRUE(p.complete);
  EXPECT_EQ(p.steps.size(), 3u);
  EXPECT_EQ(p.model, "equilibrium");
  EXPECT_NE(out().find("verified: the equilibrium analysis"), std::string::npos) << out();
}

TEST_F(PlanCommandTest, BadInputExitsTwoWithAClearMessage) {
  EXPECT_EQ(run(path("graph.json") + " --target 99"), 2);
  EXPECT_NE(err().find("--target 99"), std::string::npos) << err();
  EXPECT_EQ(run(path("graph.json") + " --target 1"), 2);
  EXPECT_NE(err().find("table"), std::string::npos) << err();
  EXPECT_EQ(run(path("graph_no_samples.json")), 2);
  EXPECT_NE(err().find("per-sample"), std::string::npos) << err();
  EXPECT_EQ(run(path("empty.json")), 2);
  EXPECT_NE(err().find("no object could be fitted"), std::string::npos) << err();
  EXPECT_EQ(run(path("missing.json")), 2);
  EXPECT_EQ(run(path("graph.json") + " --epsilon 2"), 2);
  EXPECT_NE(err().find("epsilon"), std::string::npos) << err();
  EXPECT_EQ(run(path("graph.json") + " --hands 0"), 2);
  EXPECT_EQ(run(path("graph.json") + " --model magic"), 2);
}

// Issue 6: the pipeline runs unchanged on a raw cloud (--labels none segments it first).
TEST_F(PlanCommandTest, RawCloudIsSegmentedThenPlanned) {
  const std::string pcd = std::string(CAIRN_SOURCE_DIR) + "/examples/scene.pcd";
  ASSERT_EQ(run("'" + pcd + "' --labels none -m 50 --json " + path("raw.json")), 0) << err();
  const reasoning::RemovalPlan p = plan("raw.json");
  EXPECT_TRUE(p.complete);
  EXPECT_GE(p.steps.size(), 3u);  // at least the separated objects
  EXPECT_EQ(run("'" + pcd + "' --labels bogus"), 2);
}

}  // namespace
}  // namespace cairn
