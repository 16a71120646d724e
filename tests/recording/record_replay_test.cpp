// `cairn record` and `cairn replay` as real processes with Fast DDS on loopback (one domain per
// test): a recording made while the live messages are published checks like the live schedule
// (same verdict, same report), and a replayed recording recorded again holds the very same bytes
// and checks the same.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cairn/dds/participant.h"
#include "cairn/reasoning/support_graph_io.h"
#include "dds/process_harness.h"
#include "recording/recording_fixtures.h"

namespace cairn::recording {
namespace {

using namespace std::chrono_literals;
using dds::testing::Process;

constexpr auto kLong = 60s;

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> ddsArgs(int domain) {
  return {"--domain", std::to_string(domain), "--profile", "cairn_loopback", "--prefix",
          dds::testing::testPrefix()};
}

/// The live system's result writers on a test participant.
class LivePublisher {
 public:
  explicit LivePublisher(int domain)
      : participant_(dds::testing::loopbackSettings(domain), "test-live"),
        graphs_(participant_, participant_.settings().topic(dds::kGraphTopic),
                dds::kResultWriterProfile, events("graph")),
        plans_(participant_, participant_.settings().topic(dds::kPlanTopic),
               dds::kResultWriterProfile, events("plan")),
        schedules_(participant_, participant_.settings().topic(dds::kScheduleTopic),
                   dds::kResultWriterProfile, events("schedule")) {}

  static dds::EndpointEvents events(const std::string& what) {
    dds::EndpointEvents e;
    e.incompatible_qos = [what](const std::string& policy) {
      std::cerr << what << " writer: incompatible QoS " << policy << "\n";
    };
    return e;
  }

  /// Waits for a reader on every topic, then publishes graph, plan and schedule.
  bool publish(const testing::LiveScene& live, const planner::GraspSchedule& schedule) {
    for (const dds::WriterBase* w : std::vector<const dds::WriterBase*>{&graphs_, &plans_,
                                                                         &schedules_}) {
      if (!w->waitForMatched(1, kLong)) {
        std::cerr << w->topicName() << ": no reader matched\n";
        return false;
      }
    }
    return graphs_.write(dds::toMsg(live.graph, live.header)) &&
           plans_.write(dds::toMsg(live.plan, live.header, 7)) &&
           schedules_.write(dds::toMsg(schedule, live.header, 7)) &&
           graphs_.waitForAcknowledgments(kLong) && plans_.waitForAcknowledgments(kLong) &&
           schedules_.waitForAcknowledgments(kLong);
  }

 private:
  dds::Participant participant_;
  dds::Writer<cairn_msgs::msg::SupportGraphPubSubType> graphs_;
  dds::Writer<cairn_msgs::msg::RemovalPlanPubSubType> plans_;
  dds::Writer<cairn_msgs::msg::GraspSchedulePubSubType> schedules_;
};

class RecordReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (dds::testing::binDir().empty()) {
      GTEST_SKIP() << "CAIRN_BIN_DIR is not set (run through ctest)";
    }
    dir_ = dds::testing::tempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override {
    if (!dir_.empty() && !HasFailure()) std::filesystem::remove_all(dir_);  // kept on failure
  }
  std::string file(const std::string& name) const { return dir_ + "/" + name; }
  std::string cairn() const { return dds::testing::binDir() + "/cairn"; }
  int checkPlan(const std::string& args, const std::string& json) {
    const std::string command = "'" + cairn() + "' check-plan -q --samples 30 --seed 3 " + args +
                                " --json '" + file(json) + "' > '" + file(json + ".out") +
                                "' 2> '" + file(json + ".err") + "'";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  nlohmann::json verdict(const std::string& json) const {
    nlohmann::json j = nlohmann::json::parse(readFile(file(json)));
    j.erase("timing");
    j.erase("input");
    return j;
  }

  /// Records `live` with `schedule` as published on `domain`, replays it on `domain + 1` into a
  /// second recording, and checks that both recordings check like the files.
  void recordReplayAndCheck(int domain, const testing::LiveScene& live,
                            const planner::GraspSchedule& schedule, int expected_code) {
    // Live: publish while `cairn record` runs.
    {
      std::vector<std::string> rec_args = {"record",   "--out", file("live.mcap"), "--count", "3",
                                           "--duration", "90",  "--json", file("record.json")};
      for (const auto& a : ddsArgs(domain)) rec_args.push_back(a);
      Process recorder(cairn(), rec_args, file("record.log"));
      LivePublisher live_publisher(domain);
      ASSERT_TRUE(live_publisher.publish(live, schedule)) << "see " << dir_;
      ASSERT_EQ(recorder.wait(kLong), 0) << readFile(file("record.log"));
    }
    const nlohmann::json summary = nlohmann::json::parse(readFile(file("record.json")));
    EXPECT_EQ(summary["samples"], 3);

    // Replay into a second recorder.
    {
      std::vector<std::string> rec_args = {"record", "--out", file("replayed.rec"), "--count",
                                           "3",      "--duration", "90", "-q"};
      for (const auto& a : ddsArgs(domain + 1)) rec_args.push_back(a);
      Process recorder(cairn(), rec_args, file("record2.log"));
      std::vector<std::string> play_args = {"replay", file("live.mcap"), "--rate",  "0",
                                            "--min-readers", "1", "--wait", "60", "--hold",
                                            "0.5"};
      for (const auto& a : ddsArgs(domain + 1)) play_args.push_back(a);
      Process replayer(cairn(), play_args, file("replay.log"));
      ASSERT_EQ(replayer.wait(kLong), 0) << readFile(file("replay.log"));
      ASSERT_EQ(recorder.wait(kLong), 0) << readFile(file("record2.log"));
    }

    // Nothing lost: the replayed samples are the recorded bytes.
    const Recording a = readRecording(file("live.mcap"));
    const Recording b = readRecording(file("replayed.rec"));
    ASSERT_EQ(a.samples.size(), 3u);
    ASSERT_EQ(b.samples.size(), 3u);
    for (const RecordedSample& s : a.samples) {
      bool found = false;
      for (const RecordedSample& t : b.samples) found |= t.topic == s.topic && t.payload == s.payload;
      EXPECT_TRUE(found) << s.topic << ": the replayed bytes differ";
    }

    // The same verdict from the live schedule's files, the recording and the replayed one.
    std::ofstream(file("graph.json")) << toJson(live.graph, true).dump();
    std::ofstream(file("schedule.json")) << toJson(schedule).dump();
    EXPECT_EQ(checkPlan("--scene '" + file("graph.json") + "' --schedule '" +
                            file("schedule.json") + "'",
                        "files.json"),
              expected_code);
    EXPECT_EQ(checkPlan("--log '" + file("live.mcap") + "'", "live.json"), expected_code)
        << readFile(file("live.json.err"));
    EXPECT_EQ(checkPlan("--log '" + file("replayed.rec") + "'", "replayed.json"), expected_code)
        << readFile(file("replayed.json.err"));
    EXPECT_EQ(verdict("live.json").dump(1), verdict("files.json").dump(1));
    EXPECT_EQ(verdict("replayed.json").dump(1), verdict("files.json").dump(1));
  }

  std::string dir_;
};

TEST_F(RecordReplayTest, SafeScheduleRecordedAndReplayedChecksSafe) {
  const testing::LiveScene live = testing::stackLive(5);
  ASSERT_TRUE(live.schedule.complete);
  recordReplayAndCheck(141, live, live.schedule, 0);
}

TEST_F(RecordReplayTest, UnbracedScheduleRecordedAndReplayedChecksUnsafe) {
  const testing::LiveScene live = testing::braceLive(6);
  ASSERT_TRUE(live.schedule.complete);
  recordReplayAndCheck(143, live, checker::testing::withoutBrace(live.schedule, 3), 1);
}

}  // namespace
}  // namespace cairn::recording
