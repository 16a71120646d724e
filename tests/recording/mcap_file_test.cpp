// MCAP recordings (mcap_file.h): what McapWriter writes reads back through readRecording()
// sample for sample; an independent reader, @mcap/core run by node (tests/mcap_reader, installed
// by scripts/setup.sh), reads every message front to back and through the indexes with the
// same topics, times and bytes, and the ros2msg schemas; damage and truncation are detected;
// the plan check reads its inputs from an MCAP file as from the old format.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "cairn/core/error.h"
#include "cairn/recording/mcap_file.h"
#include "cairn/recording/recorded_inputs.h"
#include "recording/recording_fixtures.h"

namespace cairn::recording {
namespace {

namespace fs = std::filesystem;

class McapFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cairn_mcap_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  static RecordingHeader header() {
    RecordingHeader h;
    h.created = "2026-12-25T01:00:00Z";
    h.domain_id = 17;
    h.topic_prefix = "cairn";
    h.topics = {"rt/cairn/support_graph", "rt/cairn/removal_plan", "rt/cairn/grasp_schedule"};
    return h;
  }

  // Real graph, plan and schedule samples of two scenes, two graph writers, an unknown type.
  static std::vector<RecordedSample> samples() {
    std::vector<RecordedSample> s = testing::samplesOf(testing::stackLive(1));
    for (RecordedSample& x : testing::samplesOf(testing::braceLive(2))) s.push_back(x);
    s[3].writer[15] = 9;  // another writer of the graph topic: a channel of its own
    std::mt19937 rng(3);
    RecordedSample odd =
        testing::sample("odd_topic", "other_pkg::Thing", {}, s.back().receive_time_ns + 1000);
    odd.payload.resize(100);
    for (auto& b : odd.payload) b = static_cast<std::uint8_t>(rng());
    s.push_back(odd);
    return s;
  }

  void write(const std::string& p, const std::vector<RecordedSample>& s) const {
    McapWriter w(p, header());
    for (const RecordedSample& x : s) w.write(x);
    w.close();
    EXPECT_EQ(w.count(), s.size());
  }

  fs::path dir_;
};

std::string errorOf(const std::string& p) {
  try {
    readRecording(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(McapFileTest, ReadsBackEverySample) {
  const auto s = samples();
  write(path("r.mcap"), s);
  EXPECT_TRUE(isMcapFile(path("r.mcap")));
  const Recording r = readRecording(path("r.mcap"));
  EXPECT_EQ(r.header.created, header().created);
  EXPECT_EQ(r.header.domain_id, 17);
  EXPECT_EQ(r.header.topic_prefix, "cairn");
  EXPECT_EQ(r.header.topics, header().topics);
  ASSERT_EQ(r.samples.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(r.samples[i].topic, s[i].topic) << i;
    EXPECT_EQ(r.samples[i].type_name, s[i].type_name) << i;
    EXPECT_EQ(r.samples[i].receive_time_ns, s[i].receive_time_ns) << i;
    EXPECT_EQ(r.samples[i].source_time_ns, s[i].source_time_ns) << i;
    EXPECT_EQ(r.samples[i].writer, s[i].writer) << i;
    EXPECT_EQ(r.samples[i].payload, s[i].payload) << i;
  }
  // An empty recording is a valid file too.
  write(path("empty.mcap"), {});
  EXPECT_TRUE(readRecording(path("empty.mcap")).samples.empty());
}

TEST_F(McapFileTest, ThePlanCheckReadsItsInputsFromMcap) {
  const testing::LiveScene live = testing::stackLive(4);
  write(path("live.mcap"), testing::samplesOf(live));
  testing::writeRecording(path("live.rec"), testing::samplesOf(live));  // the old format
  const RecordedCheckInputs a = checkInputsFromRecording(readRecording(path("live.mcap")));
  const RecordedCheckInputs b = checkInputsFromRecording(readRecording(path("live.rec")));
  EXPECT_EQ(a.scene_seq, 4u);
  EXPECT_EQ(a.scene_seq, b.scene_seq);
  EXPECT_EQ(a.schedule_receive_time_ns, b.schedule_receive_time_ns);
  EXPECT_EQ(a.schedule.actions.size(), b.schedule.actions.size());
  EXPECT_EQ(a.graph.objects, b.graph.objects);
  EXPECT_EQ(a.graphs, 1);
  EXPECT_EQ(a.plans, 1);
  EXPECT_EQ(a.schedules, 1);
}

TEST_F(McapFileTest, DamageAndTruncationAreDetected) {
  write(path("r.mcap"), samples());
  std::ifstream in(path("r.mcap"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto variant = [&](const std::string& name, const std::string& content) {
    std::ofstream(path(name), std::ios::binary) << content;
    return errorOf(path(name));
  };
  // Cut inside the data, in the summary, and just before the closing magic.
  for (std::size_t cut : {bytes.size() / 3, bytes.size() - 200, bytes.size() - 4}) {
    EXPECT_NE(variant("cut.mcap", bytes.substr(0, cut)), "") << "cut at " << cut;
  }
  // A byte of the first graph payload flipped: the chunk's CRC.
  ASSERT_NE(bytes.find("cairn_msgs/msg/SupportGraph"), std::string::npos);
  std::string flipped = bytes;
  const std::size_t payload = bytes.size() / 4;  // inside the first graph's chunk
  flipped[payload] = static_cast<char>(flipped[payload] ^ 0x40);
  EXPECT_NE(variant("flipped.mcap", flipped), "");
  // Not MCAP and not the old format.
  EXPECT_NE(variant("junk.mcap", "\x89MCAP0\r\nnothing"), "");
}

// The independent reader: node + @mcap/core 2.2.2 (tests/mcap_reader/package.json).
TEST_F(McapFileTest, FoxglovesReaderReadsEveryMessage) {
  const std::string reader = std::string(CAIRN_SOURCE_DIR) + "/tests/mcap_reader";
  if (std::system("command -v node >/dev/null 2>&1") != 0 ||
      !fs::exists(reader + "/node_modules/@mcap/core")) {
    GTEST_SKIP() << "the independent MCAP reader is not installed (node and " << reader
                 << "/node_modules: scripts/setup.sh runs npm ci there)";
  }
  const auto s = samples();
  write(path("r.mcap"), s);
  const std::string out = path("read.json");
  ASSERT_EQ(std::system(("node '" + reader + "/read_mcap.js' '" + path("r.mcap") + "' > '" + out +
                         "' 2> '" + out + ".err'")
                            .c_str()),
            0)
      << "@mcap/core rejected the file; see " << out << ".err";
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["header"]["profile"], "ros2");
  EXPECT_EQ(j["statistics"]["messages"], std::to_string(s.size()));
  EXPECT_EQ(j["statistics"]["chunks"], s.size());
  EXPECT_EQ(j["statistics"]["metadata"], 1);
  // Schemas: the three cairn types, ros2msg, each starting with its .msg and carrying the types
  // it uses; the unknown type has none.
  ASSERT_EQ(j["schemas"].size(), 3u);
  for (const auto& schema : j["schemas"]) {
    EXPECT_EQ(schema["encoding"], "ros2msg");
    const std::string text = schema["text"];
    EXPECT_NE(text.find("MSG: cairn_msgs/Header"), std::string::npos) << schema["name"];
    EXPECT_NE(text.find("MSG: builtin_interfaces/Time"), std::string::npos) << schema["name"];
  }
  EXPECT_EQ(j["schemas"][0]["name"], "cairn_msgs/msg/SupportGraph");
  ASSERT_EQ(j["channels"].size(), 5u);  // graph x2 writers, plan, schedule, odd
  for (const auto& c : j["channels"]) EXPECT_EQ(c["encoding"], "cdr");
  // Front to back: file order; through the indexes: log time order (distinct times here).
  std::vector<std::size_t> by_time(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) by_time[i] = i;
  std::stable_sort(by_time.begin(), by_time.end(), [&](std::size_t a, std::size_t b) {
    return s[a].receive_time_ns < s[b].receive_time_ns;
  });
  for (const char* kind : {"stream", "indexed"}) {
    const auto& messages = j[kind];
    ASSERT_EQ(messages.size(), s.size()) << kind;
    for (std::size_t k = 0; k < s.size(); ++k) {
      const std::size_t i = std::string(kind) == "stream" ? k : by_time[k];
      const auto& m = messages[k];
      EXPECT_EQ(m["topic"], s[i].topic.substr(2)) << kind << " " << i;  // "/cairn/..." for "rt/cairn/..."
      EXPECT_EQ(m["log_time"], std::to_string(s[i].receive_time_ns)) << kind << " " << i;
      EXPECT_EQ(m["publish_time"], std::to_string(s[i].source_time_ns)) << kind << " " << i;
      EXPECT_EQ(m["size"], s[i].payload.size()) << kind << " " << i;
      long sum = 0;
      for (std::uint8_t b : s[i].payload) sum += b;
      EXPECT_EQ(m["sum"], sum) << kind << " " << i;
    }
  }
}

}  // namespace
}  // namespace cairn::recording
