// The LP-failure path: an iteration limit of 1 (EquilibriumOptions::max_iterations) stops CLP
// before the optimum of every LP. The equilibrium check reports kLpFailed with CLP's status and
// the objects as not motionless; the support analysis, the probabilistic graph and
// `cairn analyze` turn it into warnings, never a crash; a negative limit is bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "apps/cli_fixture.h"
#include "cairn/core/error.h"
#include "cairn/perception/probabilistic_scene.h"
#include "cairn/reasoning/contact_detector.h"
#include "cairn/reasoning/equilibrium_check.h"
#include "cairn/reasoning/support_analysis.h"
#include "cairn/reasoning/support_graph.h"
#include "reasoning/removal_scenes.h"
#include "scene_builders.h"

namespace cairn::reasoning {
namespace {

using testing::addObject;
using testing::makeBox;
using testing::tableScene;

// The scene of every test: the board leaning against a box (scene_builders.h); its centre of
// mass lies outside its support polygon, so steq-sp needs LPs.
using testing::leaningBoard;

EquilibriumOptions failing() {
  EquilibriumOptions o;
  o.max_iterations = 1;
  return o;
}

bool anyContains(const std::vector<std::string>& lines, const std::string& part) {
  for (const auto& l : lines) {
    if (l.find(part) != std::string::npos) return true;
  }
  return false;
}

TEST(LpFailure, OptionIsValidated) {
  EquilibriumOptions o;
  std::string why;
  EXPECT_TRUE(o.isValid(&why));
  o.max_iterations = -1;
  EXPECT_FALSE(o.isValid(&why));
  EXPECT_NE(why.find("max_iterations"), std::string::npos) << why;
  const Scene s = leaningBoard();
  EXPECT_THROW(EquilibriumCheck(s, findContacts(s), o), InputError);
  SupportAnalysisOptions a;
  a.equilibrium = o;
  EXPECT_THROW(analyzeSupport(s, a), InputError);
}

TEST(LpFailure, EquilibriumCheckReportsTheFailedComponents) {
  Scene s = tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.05}, {0.1, 0.2, 0.1}));
  const std::vector<Contact> contacts = findContacts(s);
  // Solved normally: motionless.
  const EquilibriumResult ok = checkEquilibrium(s, contacts);
  ASSERT_TRUE(ok.ok()) << ok.message;
  EXPECT_TRUE(ok.motionless(2));
  // One iteration cannot reach the optimum (the all-slack start is infeasible).
  const EquilibriumResult r = checkEquilibrium(s, contacts, failing());
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status, EquilibriumStatus::kLpFailed);
  EXPECT_NE(r.message.find("CLP status"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("object 2"), std::string::npos) << r.message;
  EXPECT_EQ(r.lp_solved, 1);
  ASSERT_NE(r.find(2), nullptr);
  EXPECT_TRUE(r.find(2)->evaluated);
  EXPECT_FALSE(r.motionless(2));
  EXPECT_EQ(r.find(2)->residual, 1.0);
  ASSERT_EQ(r.contact_force.size(), contacts.size());
  for (double f : r.contact_force) EXPECT_EQ(f, -1.0);  // no optimal solution
  // The limit is per LP: the next check with the default options solves again.
  EXPECT_TRUE(checkEquilibrium(s, contacts).motionless(2));
}

TEST(LpFailure, SupportAnalysisWarnsAndReportsNotMotionless) {
  for (SupportMethod method : {SupportMethod::kStaticEquilibrium, SupportMethod::kSupportPolygon}) {
    SCOPED_TRACE(toString(method));
    SupportAnalysisOptions options;
    options.method = method;
    options.equilibrium = failing();
    const SupportRelation r = analyzeSupport(leaningBoard(), options);
    EXPECT_EQ(r.lp_status, EquilibriumStatus::kLpFailed);
    EXPECT_GT(r.lp_solved, 0);
    EXPECT_TRUE(anyContains(r.warnings, "equilibrium LP failed: CLP status"));
    // The board's LP failed: it is reported not motionless (steq-sp solves it because its
    // centre lies outside its support polygon).
    const ObjectSupport* board = r.find(3);
    ASSERT_NE(board, nullptr);
    EXPECT_TRUE(board->motionless_known);
    EXPECT_FALSE(board->motionless);
    if (method == SupportMethod::kStaticEquilibrium) {
      // No removal test can pass without a motionless object: no edges, every object
      // reported unsupported with its failed state.
      EXPECT_TRUE(r.edges.empty());
      EXPECT_TRUE(anyContains(r.warnings, "has no supporter (not motionless"));
    }
  }
}

// The leaning scene as Gaussians of standard deviation 0.5 mm around its primitives.
perception::ProbabilisticScene probabilisticLeaning() {
  return testing::nearlyCertain(leaningBoard(), 5e-4);
}

TEST(LpFailure, SupportGraphCountsFailedSamplesAndWarns) {
  SupportGraphOptions options;
  options.samples = 20;
  options.threads = 2;
  options.analysis.equilibrium = failing();
  const SupportGraph g = estimateSupportGraph(probabilisticLeaning(), options);
  EXPECT_EQ(g.failed_samples, 0);  // analysed, with failed LPs
  EXPECT_EQ(g.lp_failures, 20);
  EXPECT_TRUE(anyContains(g.warnings, "an equilibrium LP failed in 20 of 20 samples"));
  // Bottom-up edges need no LP and are still found.
  EXPECT_EQ(g.probability(kTableId, 2), 1.0);
}

namespace fs = std::filesystem;

class LpFailureCommand : public testing::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    if (IsSkipped()) return;
    write("leaning.json", toJson(probabilisticLeaning()));
    scene_ = root_ / "leaning.json";
  }
  // Runs `cairn ARGS`; returns the exit code, stdout and stderr in *out / *err.
  int run(const std::string& args, std::string* out, std::string* err) {
    const int code = CliTest::run(args);
    *out = this->out();
    *err = this->err();
    return code;
  }

  fs::path scene_;
};

TEST_F(LpFailureCommand, AnalyzeWarnsInsteadOfCrashing) {
  std::string out, err;
  // Probabilistic: every sample's LPs fail; the graph is still written, with the warning.
  const fs::path graph = root_ / "graph.json";
  EXPECT_EQ(run("analyze '" + scene_.string() + "' --method prob -m 10 --threads 1 " +
                    "--lp-iterations 1 --json '" + graph.string() + "'",
                &out, &err),
            0)
      << err;
  EXPECT_NE(err.find("warning: an equilibrium LP failed in 10 of 10 samples"), std::string::npos)
      << err;
  EXPECT_TRUE(fs::exists(graph));
  EXPECT_NE(testing::readFile(graph).find("an equilibrium LP failed"), std::string::npos);
  // Deterministic steq-sp: the failed LP is named, the board reported not motionless.
  EXPECT_EQ(run("analyze '" + scene_.string() + "' --method steq-sp --lp-iterations 1", &out,
                &err),
            0)
      << err;
  EXPECT_NE(err.find("warning: equilibrium LP failed: CLP status"), std::string::npos) << err;
  const size_t board = out.find("\n3 ");  // the board's row of the object table
  ASSERT_NE(board, std::string::npos) << out;
  const std::string row = out.substr(board + 1, out.find('\n', board + 1) - board - 1);
  EXPECT_NE(row.find(" no "), std::string::npos) << row;
  // Without the limit: no warning about LPs.
  EXPECT_EQ(run("analyze '" + scene_.string() + "' --method steq-sp", &out, &err), 0) << err;
  EXPECT_EQ(err.find("LP failed"), std::string::npos) << err;
  // A negative limit is unusable input.
  EXPECT_EQ(run("analyze '" + scene_.string() + "' --method steq-sp --lp-iterations -1", &out,
                &err),
            2);
  EXPECT_NE(err.find("max_iterations"), std::string::npos) << err;
}

}  // namespace
}  // namespace cairn::reasoning
