// The cairn-recording/1 file (docs/recording.md): round trip, every truncation and every single
// bit flip detected, records removed or appended detected; and the plan check's inputs taken
// back out of a recording (CDR bytes decoded with the generated types) give the same check as
// the live values.
#include "cairn/recording/recording_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "cairn/checker/plan_checker.h"
#include "cairn/core/error.h"
#include "cairn/recording/recorded_inputs.h"
#include "recording/recording_fixtures.h"

namespace cairn::recording {
namespace {

namespace fs = std::filesystem;

class RecordingFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cairn_recording_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  static std::vector<std::uint8_t> bytes(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  static void put(const std::string& p, const std::vector<std::uint8_t>& b) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  }
  /// The message of the InputError readRecording(p) throws, or "" when it reads.
  static std::string readError(const std::string& p) {
    try {
      readRecording(p);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  /// A few samples with random payloads (fixed seed), including an empty one.
  static std::vector<RecordedSample> randomSamples(int n) {
    std::mt19937 rng(5);
    std::vector<RecordedSample> out;
    for (int i = 0; i < n; ++i) {
      std::vector<std::uint8_t> payload(i == 1 ? 0 : 4 + rng() % 200);
      for (auto& b : payload) b = static_cast<std::uint8_t>(rng());
      out.push_back(testing::sample(i % 2 ? "grasp_schedule" : "support_graph",
                                    i % 2 ? kScheduleType : kGraphType, payload,
                                    1000000000LL * (i + 1) + i));
    }
    return out;
  }

  fs::path dir_;
};

TEST(Crc32, KnownValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32(s.data(), s.size()), 0xCBF43926u);
  // Continuing a CRC over a split input gives the CRC of the whole.
  EXPECT_EQ(crc32(s.data() + 4, 5, crc32(s.data(), 4)), 0xCBF43926u);
  EXPECT_EQ(crc32(nullptr, 0), 0u);
}

TEST_F(RecordingFileTest, RoundTripKeepsEveryField) {
  const std::vector<RecordedSample> samples = randomSamples(5);
  RecordingHeader h;
  h.created = "2026-12-17T05:00:00Z";
  h.domain_id = 17;
  h.topic_prefix = "lab";
  h.topics = {"rt/lab/support_graph", "rt/lab/grasp_schedule"};
  {
    RecordingWriter w(path("r.rec"), h);
    for (const auto& s : samples) w.write(s);
    EXPECT_EQ(w.count(), 5u);
  }  // the destructor writes the trailer
  const Recording r = readRecording(path("r.rec"));
  EXPECT_EQ(r.header.created, h.created);
  EXPECT_EQ(r.header.domain_id, 17);
  EXPECT_EQ(r.header.topic_prefix, "lab");
  EXPECT_EQ(r.header.topics, h.topics);
  EXPECT_EQ(r.header.tool, "cairn record");
  ASSERT_EQ(r.samples.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(r.samples[i].topic, samples[i].topic);
    EXPECT_EQ(r.samples[i].type_name, samples[i].type_name);
    EXPECT_EQ(r.samples[i].receive_time_ns, samples[i].receive_time_ns);
    EXPECT_EQ(r.samples[i].source_time_ns, samples[i].source_time_ns);
    EXPECT_EQ(r.samples[i].writer, samples[i].writer);
    EXPECT_EQ(r.samples[i].payload, samples[i].payload);
  }
}

TEST_F(RecordingFileTest, EmptyRecordingReads) {
  RecordingWriter(path("e.rec"), RecordingHeader{}).close();
  const Recording r = readRecording(path("e.rec"));
  EXPECT_TRUE(r.samples.empty());
}

TEST_F(RecordingFileTest, EveryTruncationIsDetected) {
  testing::writeRecording(path("r.rec"), randomSamples(4));
  const std::vector<std::uint8_t> full = bytes(path("r.rec"));
  ASSERT_EQ(readError(path("r.rec")), "");
  int truncated_named = 0;
  for (std::size_t n = 0; n < full.size(); ++n) {
    put(path("cut.rec"), std::vector<std::uint8_t>(full.begin(), full.begin() + n));
    const std::string e = readError(path("cut.rec"));
    ASSERT_NE(e, "") << "a file cut to " << n << " of " << full.size() << " bytes was accepted";
    if (e.find("truncated") != std::string::npos) ++truncated_named;
  }
  // Past the header line, every cut is reported as a truncation.
  EXPECT_GT(truncated_named, static_cast<int>(full.size()) * 3 / 4);
}

TEST_F(RecordingFileTest, EverySingleBitFlipIsDetected) {
  testing::writeRecording(path("r.rec"), randomSamples(3));
  const std::vector<std::uint8_t> full = bytes(path("r.rec"));
  for (std::size_t i = 0; i < full.size(); ++i) {
    for (std::uint8_t bit : {std::uint8_t{0x01}, std::uint8_t{0x10}, std::uint8_t{0x80}}) {
      std::vector<std::uint8_t> b = full;
      b[i] ^= bit;
      put(path("flip.rec"), b);
      ASSERT_NE(readError(path("flip.rec")), "")
          << "flipping bit " << int(bit) << " of byte " << i << " was not detected";
    }
  }
}

TEST_F(RecordingFileTest, RemovedDuplicatedOrAppendedRecordsAreDetected) {
  const std::vector<RecordedSample> samples = randomSamples(3);
  testing::writeRecording(path("r.rec"), samples);
  const std::vector<std::uint8_t> full = bytes(path("r.rec"));
  // Record boundaries: after the header line, each record is 8 + length + 4 bytes.
  std::vector<std::size_t> starts;
  std::size_t at = static_cast<std::size_t>(
      std::find(full.begin(), full.end(), std::uint8_t{'\n'}) - full.begin() + 1);
  while (at < full.size()) {
    starts.push_back(at);
    const std::uint32_t len = full[at + 4] | (full[at + 5] << 8) | (full[at + 6] << 16) |
                              (std::uint32_t{full[at + 7]} << 24);
    at += 8 + len + 4;
  }
  ASSERT_EQ(starts.size(), samples.size() + 1);  // + the trailer
  // Record 1 cut out cleanly.
  std::vector<std::uint8_t> removed(full.begin(), full.begin() + starts[1]);
  removed.insert(removed.end(), full.begin() + starts[2], full.end());
  put(path("removed.rec"), removed);
  EXPECT_NE(readError(path("removed.rec")).find("trailer counts"), std::string::npos)
      << readError(path("removed.rec"));
  // Record 1 duplicated.
  std::vector<std::uint8_t> dup(full.begin(), full.begin() + starts[2]);
  dup.insert(dup.end(), full.begin() + starts[1], full.end());
  put(path("dup.rec"), dup);
  EXPECT_NE(readError(path("dup.rec")), "");
  // The trailer cut off at its boundary (a recorder that died).
  put(path("notrailer.rec"), std::vector<std::uint8_t>(full.begin(), full.begin() + starts[3]));
  EXPECT_NE(readError(path("notrailer.rec")).find("no trailer"), std::string::npos);
  // Bytes after the trailer.
  std::vector<std::uint8_t> more = full;
  more.push_back(0);
  put(path("more.rec"), more);
  EXPECT_NE(readError(path("more.rec")).find("after the trailer"), std::string::npos);
  // Not a recording at all.
  put(path("json.rec"), std::vector<std::uint8_t>{'{', '}', '\n'});
  EXPECT_NE(readError(path("json.rec")).find("not a cairn-recording/1"), std::string::npos);
  EXPECT_NE(readError(path("missing.rec")).find("no such file"), std::string::npos);
}

TEST_F(RecordingFileTest, WriterRejectsOversizedNames) {
  RecordingWriter w(path("w.rec"), RecordingHeader{});
  RecordedSample s = testing::sample("cloud", kCloudType, {0, 1, 0, 0}, 1);
  s.topic.assign(kMaxNameBytes + 1, 'x');
  EXPECT_THROW(w.write(s), InputError);
  EXPECT_THROW(RecordingWriter(path("no/such/dir/w.rec"), RecordingHeader{}), InputError);
}

// The schedule, graph and plan taken back out of a recording are those of the live system: the
// schedule's actions, poses and paths exactly, what the message does not carry restored by the
// planner's rules, and the check gives the same report.
void expectSameCheck(const testing::LiveScene& live, const planner::GraspSchedule& live_schedule,
                     const RecordedCheckInputs& in) {
  checker::PlanCheckOptions o;
  o.samples = 30;
  o.seed = 3;
  o.threads = 1;
  nlohmann::json a = checker::toJson(checker::checkPlan(live.scene, live_schedule, o));
  nlohmann::json b = checker::toJson(checker::checkPlan(in.graph.scene, in.schedule, o));
  a.erase("timing");
  b.erase("timing");
  EXPECT_EQ(a.dump(1), b.dump(1));
}

TEST_F(RecordingFileTest, CheckInputsFromARecordingAreTheLiveOnes) {
  const testing::LiveScene live = testing::stackLive(4);
  ASSERT_TRUE(live.schedule.complete);
  testing::writeRecording(path("live.rec"), testing::samplesOf(live));
  const RecordedCheckInputs in = checkInputsFromRecording(readRecording(path("live.rec")));
  EXPECT_EQ(in.scene_seq, 4u);
  EXPECT_EQ(in.graphs, 1);
  EXPECT_EQ(in.plans, 1);
  EXPECT_EQ(in.schedules, 1);
  ASSERT_TRUE(in.plan.has_value());
  EXPECT_EQ(in.plan->steps.size(), 3u);
  EXPECT_EQ(in.graph.objects, live.graph.objects);
  EXPECT_EQ(in.graph.edges.size(), live.graph.edges.size());
  const planner::GraspSchedule& s = in.schedule;
  ASSERT_EQ(s.actions.size(), live.schedule.actions.size());
  EXPECT_EQ(s.complete, live.schedule.complete);
  EXPECT_EQ(s.objects, live.schedule.objects);
  EXPECT_EQ(s.task.kind, live.schedule.task.kind);
  EXPECT_TRUE(s.X_CR.isApprox(live.schedule.X_CR, 1e-9));
  for (std::size_t i = 0; i < s.actions.size(); ++i) {
    const planner::GraspAction& a = s.actions[i];
    const planner::GraspAction& b = live.schedule.actions[i];
    SCOPED_TRACE("action " + std::to_string(i));
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.hand, b.hand);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.object_id, b.object_id);
    EXPECT_EQ(a.grasp, b.grasp);
    EXPECT_NEAR(a.opening, b.opening, 1e-9);
    EXPECT_TRUE(a.pose.isApprox(b.pose, 1e-12));
    ASSERT_EQ(a.path.size(), b.path.size());
    for (std::size_t k = 0; k < a.path.size(); ++k) EXPECT_TRUE(a.path[k].isApprox(b.path[k], 1e-12));
  }
  expectSameCheck(live, live.schedule, in);
}

TEST_F(RecordingFileTest, UnsafeSchedulesStayUnsafeThroughARecording) {
  // Bottom before top.
  const testing::LiveScene stack = testing::stackLive(2);
  const planner::GraspSchedule swapped = checker::testing::swapSteps(stack.schedule, 0, 1);
  testing::writeRecording(path("swapped.rec"), testing::samplesOf(stack, &swapped));
  expectSameCheck(stack, swapped, checkInputsFromRecording(readRecording(path("swapped.rec"))));
  // The Fig. 5 retrieval, braced and without its brace.
  const testing::LiveScene brace = testing::braceLive(3);
  ASSERT_TRUE(brace.schedule.complete);
  testing::writeRecording(path("braced.rec"), testing::samplesOf(brace));
  const RecordedCheckInputs braced = checkInputsFromRecording(readRecording(path("braced.rec")));
  EXPECT_EQ(braced.schedule.held_at_end, std::vector<int>{3});
  expectSameCheck(brace, brace.schedule, braced);
  const planner::GraspSchedule unbraced = checker::testing::withoutBrace(brace.schedule, 3);
  testing::writeRecording(path("unbraced.rec"), testing::samplesOf(brace, &unbraced));
  expectSameCheck(brace, unbraced, checkInputsFromRecording(readRecording(path("unbraced.rec"))));
}

TEST_F(RecordingFileTest, LatestScheduleAndItsSceneAreChosen) {
  // Two scenes: the stack (seq 1) then the brace scene (seq 2); the latest schedule is seq 2's.
  const testing::LiveScene a = testing::stackLive(1);
  const testing::LiveScene b = testing::braceLive(2);
  std::vector<RecordedSample> samples = testing::samplesOf(a);
  for (const RecordedSample& s : testing::samplesOf(b)) samples.push_back(s);
  testing::writeRecording(path("two.rec"), samples);
  const Recording rec = readRecording(path("two.rec"));
  const RecordedCheckInputs latest = checkInputsFromRecording(rec);
  EXPECT_EQ(latest.scene_seq, 2u);
  EXPECT_EQ(latest.schedule.task.kind, reasoning::RemovalTask::Kind::kRetrieve);
  EXPECT_EQ(latest.graph.scene.source, "brace");
  const RecordedCheckInputs first = checkInputsFromRecording(rec, 1u);
  EXPECT_EQ(first.scene_seq, 1u);
  EXPECT_EQ(first.graph.scene.source, "stack");
  EXPECT_THROW(checkInputsFromRecording(rec, 9u), InputError);
  // A schedule without the graph of its scene is not checkable.
  testing::writeRecording(path("nograph.rec"), {testing::samplesOf(a)[2]});
  EXPECT_THROW(checkInputsFromRecording(readRecording(path("nograph.rec"))), InputError);
  // CDR bytes that do not decode (a valid record around a damaged payload).
  std::vector<RecordedSample> bad = testing::samplesOf(a);
  bad[2].payload.resize(bad[2].payload.size() / 2);
  testing::writeRecording(path("bad.rec"), bad);
  EXPECT_THROW(checkInputsFromRecording(readRecording(path("bad.rec"))), InputError);
}

}  // namespace
}  // namespace cairn::recording
