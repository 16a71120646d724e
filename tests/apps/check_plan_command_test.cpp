// `cairn check-plan` as a real process on real files: a safe schedule passes (exit 0); the same
// schedule with two steps swapped (bottom before top) fails at that step (exit 1); a removed brace
// fails (exit 1) and names the brace; truncated or tampered schedule JSON and recordings are bad
// input (exit 2); a recording of the live messages gives the same verdict as the files; a
// schedule written by `cairn schedule --json` checks; `cairn record` / `cairn replay` exit codes.
#include "apps/cli_fixture.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cairn/reasoning/support_graph_io.h"
#include "recording/recording_fixtures.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;
using recording::testing::LiveScene;

using testing::readFile;

/// The scenes and schedules, made once for the whole suite.
struct Inputs {
  LiveScene stack = recording::testing::stackLive(1);
  LiveScene brace = recording::testing::braceLive(2);
  planner::GraspSchedule swapped = checker::testing::swapSteps(stack.schedule, 0, 1);
  planner::GraspSchedule unbraced = checker::testing::withoutBrace(brace.schedule, 3);
};

class CheckPlanCommandTest : public testing::CliTest {
 protected:
  static void SetUpTestSuite() { inputs_ = new Inputs(); }
  static void TearDownTestSuite() {
    delete inputs_;
    inputs_ = nullptr;
  }

  void SetUp() override {
    CliTest::SetUp();
    if (IsSkipped()) return;
    const Inputs& in = *inputs_;
    ASSERT_TRUE(in.stack.schedule.complete);
    ASSERT_TRUE(in.brace.schedule.complete);
    write("stack_graph.json", toJson(in.stack.graph, /*include_samples=*/true));
    write("stack_scene.json", toJson(in.stack.scene));
    write("stack_plan.json", toJson(in.stack.plan));
    write("stack.json", toJson(in.stack.schedule));
    write("swapped.json", toJson(in.swapped));
    write("brace_graph.json", toJson(in.brace.graph, true));
    write("braced.json", toJson(in.brace.schedule));
    write("unbraced.json", toJson(in.unbraced));
  }

  int check(const std::string& args) { return run("check-plan --samples 30 --seed 3 " + args); }
  /// The report without what legitimately differs between runs on different inputs.
  nlohmann::json verdict(const std::string& name) const {
    nlohmann::json j = json(name);
    j.erase("timing");
    j.erase("input");
    return j;
  }

  static Inputs* inputs_;
};

Inputs* CheckPlanCommandTest::inputs_ = nullptr;

TEST_F(CheckPlanCommandTest, SafeSchedulePasses) {
  ASSERT_EQ(check("--scene " + path("stack_graph.json") + " --schedule " + path("stack.json") +
                  " --json " + path("r.json")),
            0)
      << out() << err();
  EXPECT_NE(out().find("verdict: SAFE"), std::string::npos) << out();
  const nlohmann::json r = json("r.json");
  EXPECT_EQ(r["format"], "cairn-plan-check/1");
  EXPECT_EQ(r["safe"], true);
  EXPECT_EQ(r["first_failing_step"], -1);
  EXPECT_EQ(r["steps"].size(), 3u);
  EXPECT_EQ(r["options"]["samples"], 30);
  EXPECT_EQ(r["input"]["schedule"], file("stack.json"));
  // The probabilistic scene alone gives the same verdict as its support graph (on the graph's
  // posterior, the paper's: a scene file does not say which one the schedule was planned on).
  ASSERT_EQ(check("--scene " + path("stack_scene.json") + " --schedule " + path("stack.json") +
                  " --method prob --json " + path("r2.json")),
            0)
      << out() << err();
  EXPECT_EQ(verdict("r.json"), verdict("r2.json"));
}

TEST_F(CheckPlanCommandTest, BottomBeforeTopFailsAtThatStep) {
  ASSERT_EQ(check("--scene " + path("stack_graph.json") + " --schedule " + path("swapped.json") +
                  " --json " + path("r.json")),
            1)
      << out() << err();
  EXPECT_NE(out().find("verdict: UNSAFE - first failure: step 0 (remove object 2"),
            std::string::npos)
      << out();
  const nlohmann::json r = json("r.json");
  EXPECT_EQ(r["safe"], false);
  EXPECT_EQ(r["first_failing_step"], 0);
  EXPECT_EQ(r["steps"][0]["remove"], 2);
  EXPECT_EQ(r["steps"][0]["safe"], false);
  EXPECT_GT(r["steps"][0]["risk"].get<double>(), 0.9);
  EXPECT_EQ(r["steps"][0]["at_risk"][0]["object"], 3);
}

TEST_F(CheckPlanCommandTest, RemovedBraceFails) {
  ASSERT_EQ(check("--scene " + path("brace_graph.json") + " --schedule " + path("braced.json")), 0)
      << out() << err();
  ASSERT_EQ(check("--scene " + path("brace_graph.json") + " --schedule " + path("unbraced.json") +
                  " --json " + path("r.json")),
            1)
      << out() << err();
  const nlohmann::json r = json("r.json");
  EXPECT_EQ(r["first_failing_step"], 0);
  EXPECT_EQ(r["steps"][0]["brace_needed"], true);
  EXPECT_EQ(r["steps"][0]["brace_present"], false);
  EXPECT_EQ(r["steps"][0]["suggested_brace"], 3);
  EXPECT_NE(r["first_failure"].get<std::string>().find("a brace is needed"), std::string::npos)
      << r["first_failure"];
}

TEST_F(CheckPlanCommandTest, PhysicsReportsFallsPerStep) {
  ASSERT_EQ(check("--physics --physics-samples 3 --scene " + path("stack_graph.json") +
                  " --schedule " + path("swapped.json") + " --json " + path("r.json")),
            1)
      << out() << err();
  const nlohmann::json r = json("r.json");
  EXPECT_EQ(r["options"]["physics"], true);
  ASSERT_TRUE(r["steps"][0]["physics"].is_object());
  EXPECT_GT(r["steps"][0]["physics"]["fall_fraction"].get<double>(), 0.5);
  EXPECT_NE(err().find("physics"), std::string::npos) << err();  // progress
}

TEST_F(CheckPlanCommandTest, TruncatedOrTamperedScheduleIsBadInput) {
  const std::string text = readFile(root_ / "stack.json");
  writeText("cut.json", text.substr(0, text.size() / 2));
  EXPECT_EQ(check("--scene " + path("stack_graph.json") + " --schedule " + path("cut.json")), 2);
  EXPECT_NE(err().find("not valid JSON"), std::string::npos) << err();
  // An action on an object the scene does not have.
  nlohmann::json j = json("stack.json");
  j["actions"][1]["object"] = 9;
  write("unknown.json", j);
  EXPECT_EQ(check("--scene " + path("stack_graph.json") + " --schedule " + path("unknown.json")), 2);
  // An action kind that does not exist, a lift moved before its grasp.
  j = json("stack.json");
  j["actions"][0]["action"] = "throw";
  write("kind.json", j);
  EXPECT_EQ(check("--scene " + path("stack_graph.json") + " --schedule " + path("kind.json")), 2);
  j = json("stack.json");
  std::swap(j["actions"][0], j["actions"][1]);
  write("order.json", j);
  EXPECT_EQ(check("--scene " + path("stack_graph.json") + " --schedule " + path("order.json")), 2);
  // The grasp poses moved away from their objects (the schedule of another scene).
  EXPECT_EQ(check("--scene " + path("stack_graph.json") + " --schedule " + path("braced.json")), 2);
  EXPECT_NE(err().find("another scene"), std::string::npos) << err();
  // Not a schedule; not a scene.
  EXPECT_EQ(check("--scene " + path("stack_graph.json") + " --schedule " + path("stack_plan.json")),
            2);
  EXPECT_EQ(check("--scene " + path("stack_plan.json") + " --schedule " + path("stack.json")), 2);
  EXPECT_EQ(check("--scene " + path("missing.json") + " --schedule " + path("stack.json")), 2);
}

TEST_F(CheckPlanCommandTest, UsageErrorsAreBadInput) {
  EXPECT_EQ(run("check-plan --help"), 0);
  EXPECT_NE(out().find("--physics"), std::string::npos);
  EXPECT_EQ(run("check-plan"), 2);
  EXPECT_EQ(run("check-plan --scene " + path("stack_graph.json")), 2);
  EXPECT_EQ(run("check-plan --scene " + path("stack_graph.json") + " --schedule " +
                path("stack.json") + " --log " + path("x.rec")),
            2);
  EXPECT_EQ(run("check-plan --samples 0 --scene " + path("stack_graph.json") + " --schedule " +
                path("stack.json")),
            2);
  EXPECT_EQ(run("check-plan --epsilon 1.5 --scene " + path("stack_graph.json") + " --schedule " +
                path("stack.json")),
            2);
}

TEST_F(CheckPlanCommandTest, RecordingGivesTheSameVerdictAsTheFiles) {
  const Inputs& in = *inputs_;
  recording::testing::writeRecording(file("stack.rec"), recording::testing::samplesOf(in.stack));
  recording::testing::writeRecording(file("swapped.rec"),
                                     recording::testing::samplesOf(in.stack, &in.swapped));
  recording::testing::writeRecording(file("unbraced.rec"),
                                     recording::testing::samplesOf(in.brace, &in.unbraced));
  struct Case {
    std::string rec, graph, schedule;
    int code;
  };
  for (const Case& c : {Case{"stack.rec", "stack_graph.json", "stack.json", 0},
                        Case{"unbraced.rec", "brace_graph.json", "unbraced.json", 1}}) {
    SCOPED_TRACE(c.rec);
    ASSERT_EQ(check("--log " + path(c.rec) + " --json " + path("log.json")), c.code)
        << out() << err();
    ASSERT_EQ(check("--scene " + path(c.graph) + " --schedule " + path(c.schedule) + " --json " +
                    path("files.json")),
              c.code)
        << out() << err();
    EXPECT_EQ(verdict("log.json").dump(1), verdict("files.json").dump(1));
    EXPECT_EQ(json("log.json")["input"]["log"], file(c.rec));
  }
}

TEST_F(CheckPlanCommandTest, RecordedScheduleReorderedAgainstItsPlanIsBadInput) {
  // Bottom before top: unsafe on its own (the files), not the recorded plan (the recording).
  const Inputs& in = *inputs_;
  recording::testing::writeRecording(file("swapped.rec"),
                                     recording::testing::samplesOf(in.stack, &in.swapped));
  EXPECT_EQ(check("--scene " + path("stack_graph.json") + " --schedule " + path("swapped.json")),
            1)
      << out() << err();
  EXPECT_EQ(check("--log " + path("swapped.rec")), 2) << out() << err();
  EXPECT_NE(err().find("(grasp of object 2): in step 0, where the plan step 0 removes object 3"),
            std::string::npos)
      << err();
}

TEST_F(CheckPlanCommandTest, TruncatedOrTamperedRecordingIsBadInput) {
  recording::testing::writeRecording(file("stack.rec"),
                                     recording::testing::samplesOf(inputs_->stack));
  const std::string full = readFile(root_ / "stack.rec");
  writeText("cut.rec", full.substr(0, full.size() - 7));
  EXPECT_EQ(check("--log " + path("cut.rec")), 2);
  EXPECT_NE(err().find("truncated"), std::string::npos) << err();
  std::string flipped = full;
  flipped[full.size() / 2] ^= 0x04;  // inside the schedule's or graph's CDR bytes
  writeText("flipped.rec", flipped);
  EXPECT_EQ(check("--log " + path("flipped.rec")), 2);
  EXPECT_NE(err().find("CRC mismatch"), std::string::npos) << err();
  // A recording without a schedule.
  recording::testing::writeRecording(
      file("graph_only.rec"), {recording::testing::samplesOf(inputs_->stack)[0]});
  EXPECT_EQ(check("--log " + path("graph_only.rec")), 2);
  EXPECT_NE(err().find("no grasp schedule"), std::string::npos) << err();
  // Replaying a damaged recording is refused before anything is published.
  EXPECT_EQ(run("replay --profile cairn_loopback --domain 149 " + path("cut.rec")), 2);
}

TEST_F(CheckPlanCommandTest, RecordAndReplayExitCodes) {
  EXPECT_EQ(run("record --help"), 0);
  EXPECT_NE(out().find("--duration"), std::string::npos);
  EXPECT_EQ(run("replay --help"), 0);
  EXPECT_EQ(run("record"), 2);  // --out is required
  EXPECT_EQ(run("replay"), 2);
  const std::string dds = " --profile cairn_loopback --domain 149 --prefix cairn_cli_test_" +
                          std::to_string(::getpid());
  EXPECT_EQ(run("record --out " + path("x.rec") + " --topics nosuch --duration 0.2" + dds), 2);
  EXPECT_NE(err().find("unknown topic"), std::string::npos) << err();
  EXPECT_EQ(run("record --out " + path("no/such/dir/x.rec") + " --duration 0.2" + dds), 2);
  // Nothing is published: --count not reached (exit 1), but the file is a complete recording,
  // renamed onto the existing file when closed (no temporary file is left).
  writeText("empty.rec", "an older file");
  EXPECT_EQ(run("record --out " + path("empty.rec") + " --duration 0.5 --count 1 --json " +
                path("summary.json") + dds),
            1)
      << out() << err();
  EXPECT_EQ(json("summary.json")["complete"], false);
  EXPECT_TRUE(recording::readRecording(file("empty.rec")).samples.empty());
  for (const auto& e : fs::directory_iterator(root_)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
  EXPECT_EQ(run("replay --rate 0 --wait 0.2 --hold 0 " + path("empty.rec") + dds), 0) << err();
  EXPECT_EQ(run("replay --rate -1 " + path("empty.rec") + dds), 2);
}

TEST_F(CheckPlanCommandTest, ScheduleWrittenByCairnScheduleChecks) {
  ASSERT_EQ(run("schedule " + path("stack_graph.json") + " --plan " + path("stack_plan.json") +
                " --json " + path("s.json")),
            0)
      << out() << err();
  EXPECT_EQ(check("--scene " + path("stack_graph.json") + " --schedule " + path("s.json")), 0)
      << out() << err();
}

}  // namespace
}  // namespace cairn
