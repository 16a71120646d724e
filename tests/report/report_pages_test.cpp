// `cairn report` and `cairn eval --html` opened in a real browser (headless Chromium): the
// pages run without a console error and their status element counts what the JSON holds
// (objects, edges, steps; methods, scenes). Bad input to `report` exits 2 with a clear message.
// The example scene's report is kept as a screenshot in CAIRN_ARTEFACT_DIR.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "apps/cli_fixture.h"
#include "report/chromium.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;
using testing::elementAttributes;
using testing::readFile;

const std::string kExample = std::string(CAIRN_SOURCE_DIR) + "/examples/scene.pcd";

class ReportPagesTest : public testing::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    if (IsSkipped()) return;
    if (testing::chromiumBinary().empty()) {
      GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it)";
    }
  }
  // Opens `page` (with `extra` flags, e.g. a screenshot) and returns its status element's
  // attributes; expects no console message.
  std::map<std::string, std::string> open(const std::string& page, const std::string& extra = "") {
    const testing::BrowserRun b = testing::runChromium(root_ / page, "--dump-dom " + extra, root_);
    EXPECT_EQ(b.exit_code, 0) << b.console;
    EXPECT_EQ(b.console, "") << "console messages of " << page;
    auto status = elementAttributes(b.dom, "status");
    EXPECT_EQ(status.count("data-error"), 0u) << status["data-error"];
    EXPECT_EQ(status["data-done"], "yes") << b.dom.substr(0, 2000);
    return status;
  }
};

TEST_F(ReportPagesTest, ExampleSceneReportDrawsTheGraphAndThePlan) {
  // The graph and plan as separate JSON files; the page must draw exactly what they hold.
  ASSERT_EQ(run("analyze '" + kExample + "' -m 30 --iterations 300 --seed 2 --with-samples --json " +
                path("graph.json")),
            0)
      << err();
  ASSERT_LE(run("plan " + path("graph.json") + " --json " + path("plan.json")), 1) << err();
  ASSERT_EQ(run("report " + path("graph.json") + " --cloud '" + kExample + "' --plan " +
                path("plan.json") + " --no-schedule -o " + path("report.html") + " --json " +
                path("summary.json")),
            0)
      << err();
  const nlohmann::json graph = json("graph.json"), plan = json("plan.json"),
                       summary = json("summary.json");
  ASSERT_GE(graph["objects"].size(), 2u);
  ASSERT_FALSE(plan["steps"].empty());
  // One browser run reads the page's status and keeps the screenshot the README shows.
  const fs::path artefacts = CAIRN_ARTEFACT_DIR;
  fs::create_directories(artefacts);
  const fs::path png = artefacts / "report_example.png";
  fs::remove(png);
  // Step 1 selected: what it removes, braces and puts at risk is marked, the rest is not.
  auto status = open("report.html#step=0",
                     "--screenshot='" + png.string() + "' --window-size=1400,1900");
  const nlohmann::json& first = plan["steps"][0];
  const std::size_t at_risk = first.value("at_risk", nlohmann::json::array()).size();
  EXPECT_EQ(status["data-selected"], "0");
  EXPECT_EQ(status["data-removed"], "1");
  EXPECT_EQ(status["data-braced"], std::to_string(first["brace"].size()));
  EXPECT_EQ(status["data-at-risk"], std::to_string(at_risk));
  EXPECT_EQ(status["data-gone"], "0");
  EXPECT_EQ(status["data-marked"], std::to_string(1 + first["brace"].size() + at_risk));
  EXPECT_EQ(status["data-objects"], std::to_string(graph["objects"].size()));
  EXPECT_EQ(status["data-edges"], std::to_string(graph["edges"].size()));
  EXPECT_EQ(status["data-steps"], std::to_string(plan["steps"].size()));
  EXPECT_EQ(status["data-actions"], "0");
  EXPECT_EQ(status["data-samples"], std::to_string(summary["samples"].get<int>()));
  EXPECT_EQ(status["data-samples"], std::to_string(6 * graph["objects"].size()));
  EXPECT_GT(std::stoi(status["data-pixels"]), 100000);  // 640 x 480 camera, most pixels valid
  if (status["data-webgl"] == "yes") {
    EXPECT_EQ(status["data-points"], std::to_string(summary["points"].get<int>()));
  }
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 20000u);
}

// The cloud as input: fitted, planned and scheduled by the command (the page's drawing is
// checked above; here what the command computed).
TEST_F(ReportPagesTest, CloudInputIsPlannedAndScheduled) {
  ASSERT_EQ(run("report '" + kExample + "' -m 20 --iterations 300 --outline-samples 3 -o " +
                path("r.html") + " --json " + path("summary.json")),
            0)
      << err();
  const nlohmann::json summary = json("summary.json");
  EXPECT_GT(summary["steps"].get<int>(), 0);
  EXPECT_GT(summary["actions"].get<int>(), summary["steps"].get<int>());  // brace/grasp/lift
  EXPECT_EQ(summary["samples"].get<int>(), 3 * summary["objects"].get<int>());
  EXPECT_LT(summary["bytes"].get<long>(), 5'000'000);
  EXPECT_EQ(static_cast<long>(fs::file_size(root_ / "r.html")), summary["bytes"].get<long>());
  EXPECT_NE(out().find("actions"), std::string::npos) << out();
}

TEST_F(ReportPagesTest, BadInputExitsTwoWithAClearMessage) {
  const std::string out = " -o " + path("r.html");
  EXPECT_EQ(run("report " + path("missing.pcd") + out), 2);
  EXPECT_NE(err().find("missing.pcd"), std::string::npos) << err();
  writeText("other.json", "{\"format\": \"something-else/1\"}");
  EXPECT_EQ(run("report " + path("other.json") + out), 2);
  EXPECT_NE(err().find("neither a support graph"), std::string::npos) << err();
  EXPECT_EQ(run("report '" + kExample + "' --three-js " + path("none.js") + out), 2);
  EXPECT_NE(err().find("libjs-three"), std::string::npos) << err();
  EXPECT_EQ(run("report '" + kExample + "' --schedule " + path("s.json") + out), 2);
  EXPECT_NE(err().find("--plan"), std::string::npos) << err();
  EXPECT_EQ(run("report '" + kExample + "' --outline-samples -1" + out), 2);
  EXPECT_NE(err().find("outline_samples"), std::string::npos) << err();
  EXPECT_FALSE(fs::exists(root_ / "r.html"));
}

TEST_F(ReportPagesTest, EvalPageShowsEveryMethodAndScene) {
  ASSERT_EQ(run("synth --scenes 3 --seed 11 --objects 2..4 --out " + path("set")), 0) << err();
  ASSERT_EQ(run("eval --dataset " + path("set") + " --gt " + path("set/support.json") +
                " -m 20 --iterations 200 --seed 3 --json " + path("eval.json") + " --html " +
                path("eval.html")),
            0)
      << err();
  const nlohmann::json eval = json("eval.json");
  auto status = open("eval.html");
  EXPECT_EQ(status["data-methods"], std::to_string(eval["methods"].size()));
  EXPECT_EQ(status["data-scenes"], std::to_string(eval["scenes"].size()));
  EXPECT_EQ(status["data-thumbnails"], "3");
  EXPECT_GT(std::stoi(status["data-bins"]), 0);
}

}  // namespace
}  // namespace cairn
