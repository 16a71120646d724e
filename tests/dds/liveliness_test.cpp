// Liveliness that tells the truth (issue 22), with real processes killed by SIGKILL and a
// foreign participant on the domain whose AUTOMATIC writer announces its liveliness every
// 250 ms. With Fast DDS 2.9's AUTOMATIC liveliness such a participant's messages kept every
// writer "alive": a killed cairn-reasoning was never reported lost by cairn-planner, a killed
// perception came back "alive" and was lost a second time (liveliness_assertion.h has the
// cause). Here each dead upstream is reported exactly once, its replacement once, and nothing
// is reported in the healthy part of the run. The times from each kill to its report are
// printed (no threshold here; scripts/liveliness_soak.sh measures them over 10 minutes).
#include <gtest/gtest.h>
#include <signal.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <thread>

#include "cairn/dds/participant.h"
#include "cairn_msgs/msg/TaskRequestPubSubTypes.h"
#include "process_harness.h"

namespace cairn::dds {
namespace {

using namespace std::chrono_literals;
using testing::isEvent;
using testing::Process;
using Clock = std::chrono::system_clock;

constexpr int kDomain = 151;
constexpr auto kWait = 60s;  // generous upper bounds for a loaded machine; not timing checks

std::vector<std::string> args(std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {"--domain", std::to_string(kDomain), "--profile",
                                "cairn_loopback", "--prefix", testing::testPrefix()};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::string bin(const std::string& name) { return testing::binDir() + "/" + name; }

// A participant of another kind on the domain: one writer with AUTOMATIC liveliness (1 s lease,
// announced every 250 ms) on a topic of its own, as a ROS 2 node's publishers have.
class ForeignParticipant {
 public:
  explicit ForeignParticipant(int domain)
      : participant_(testing::loopbackSettings(domain), "test-foreign") {
    namespace fdds = eprosima::fastdds::dds;
    fdds::Topic* topic = participant_.topic(participant_.settings().topic("foreign_chatter"),
                                            new cairn_msgs::msg::TaskRequestPubSubType());
    fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
    qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(1, 0);
    qos.liveliness().announcement_period = eprosima::fastrtps::Duration_t(0, 250'000'000);
    writer_ = participant_.publisher()->create_datawriter(topic, qos);
    EXPECT_NE(writer_, nullptr);
  }
  ~ForeignParticipant() {
    if (writer_) participant_.publisher()->delete_datawriter(writer_);
  }

 private:
  Participant participant_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

// Log lines of `event` about `topic` (relative name, e.g. "removal_plan").
int countOf(const Process& p, const std::string& event, const std::string& topic) {
  int n = 0;
  const std::string full = "rt/" + testing::testPrefix() + "/" + topic;
  for (const auto& line : p.logLines()) {
    if (line.value("event", "") == event && line.value("topic", "") == full) ++n;
  }
  return n;
}

// Milliseconds from `since` to the log line's "time" (ISO 8601 UTC with milliseconds).
long long msSince(Clock::time_point since, const nlohmann::json& line) {
  std::tm tm{};
  int ms = 0;
  const std::string t = line.value("time", "");
  if (std::sscanf(t.c_str(), "%d-%d-%dT%d:%d:%d.%dZ", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                  &tm.tm_hour, &tm.tm_min, &tm.tm_sec, &ms) != 7) {
    return -1;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  const auto at = Clock::from_time_t(timegm(&tm)) + std::chrono::milliseconds(ms);
  return std::chrono::duration_cast<std::chrono::milliseconds>(at - since).count();
}

TEST(LivelinessTest, EachKilledUpstreamIsLostOnceAndItsReplacementAliveOnce) {
  if (testing::binDir().empty()) GTEST_SKIP() << "CAIRN_BIN_DIR is not set (run through ctest)";
  const std::string dir = testing::tempDir("liveliness");
  ForeignParticipant foreign(kDomain);
  // A perception that never writes (no cloud arrives on its topic), a reasoning that never
  // plans (no graph) and a planner: the writers' liveliness alone must tell them apart. The
  // pairs: perception -> reasoning and planner (graph), reasoning -> planner (plan).
  auto perception = std::make_unique<Process>(
      bin("cairn-perception"), args({"--topic", "rt/" + testing::testPrefix() + "/no_camera"}),
      dir + "/perception.log");
  auto reasoning =
      std::make_unique<Process>(bin("cairn-reasoning"), args(), dir + "/reasoning.log");
  Process planner(bin("cairn-planner"), args(), dir + "/planner.log");
  ASSERT_FALSE(reasoning->waitForLog(isEvent("upstream_alive"), kWait).is_null())
      << "reasoning never saw perception's graph writer alive; see " << dir;
  ASSERT_TRUE(testing::waitUntil(
      [&] {
        return countOf(planner, "upstream_alive", "removal_plan") == 1 &&
               countOf(planner, "upstream_alive", "support_graph") == 1;
      },
      kWait))
      << "planner never saw reasoning's plan writer and perception's graph writer alive; see "
      << dir;

  // Healthy: longer than the 2 s lease, with nothing written, and no alarm.
  std::this_thread::sleep_for(3s);
  EXPECT_EQ(reasoning->countEvent("upstream_lost"), 0) << "false alarm; see " << dir;
  EXPECT_EQ(planner.countEvent("upstream_lost"), 0) << "false alarm; see " << dir;

  const auto perception_killed = Clock::now();
  perception->signal(SIGKILL);
  ASSERT_EQ(perception->wait(30s), 128 + SIGKILL);
  const nlohmann::json lost_graph = reasoning->waitForLog(isEvent("upstream_lost"), kWait);
  ASSERT_FALSE(lost_graph.is_null()) << "reasoning never reported the killed perception; see "
                                     << dir;
  ASSERT_TRUE(testing::waitUntil(
      [&] { return countOf(planner, "upstream_lost", "support_graph") == 1; }, kWait))
      << "planner never reported the killed perception; see " << dir;

  const auto reasoning_killed = Clock::now();
  reasoning->signal(SIGKILL);
  ASSERT_EQ(reasoning->wait(30s), 128 + SIGKILL);
  const std::string plan_topic = "rt/" + testing::testPrefix() + "/removal_plan";
  const nlohmann::json lost_plan = planner.waitForLog(
      [&](const nlohmann::json& l) {
        return isEvent("upstream_lost")(l) && l.value("topic", "") == plan_topic;
      },
      kWait);
  ASSERT_FALSE(lost_plan.is_null()) << "planner never reported the killed reasoning; see " << dir;

  Process second(bin("cairn-reasoning"), args(), dir + "/reasoning2.log");
  ASSERT_TRUE(testing::waitUntil(
      [&] { return countOf(planner, "upstream_alive", "removal_plan") == 2; }, kWait))
      << "planner never saw the new reasoning alive; see " << dir;
  std::cout << "perception killed -> reasoning's upstream_lost: "
            << msSince(perception_killed, lost_graph) << " ms\n"
            << "reasoning killed -> planner's upstream_lost: "
            << msSince(reasoning_killed, lost_plan) << " ms\n";

  // Past the dead participants' 5 s discovery lease, when Fast DDS removes their writers: no
  // second loss, no spurious return.
  std::this_thread::sleep_for(6s);
  const std::string the_log = dir + "/reasoning.log";
  EXPECT_EQ(countOf(planner, "upstream_lost", "removal_plan"), 1) << "see " << dir;
  EXPECT_EQ(countOf(planner, "upstream_lost", "support_graph"), 1) << "see " << dir;
  EXPECT_EQ(countOf(planner, "upstream_alive", "removal_plan"), 2) << "see " << dir;
  EXPECT_EQ(countOf(planner, "upstream_alive", "support_graph"), 1) << "see " << dir;
  EXPECT_EQ(planner.countEvent("upstream_lost"), 2) << "see " << dir;
  EXPECT_EQ(second.countEvent("upstream_lost"), 0) << "see " << dir;
  // The killed reasoning's log ends with its one report of the killed perception.
  EXPECT_EQ(reasoning->countEvent("upstream_lost"), 1) << "see " << the_log;
  EXPECT_EQ(reasoning->countEvent("upstream_alive"), 1) << "see " << the_log;

  planner.signal(SIGTERM);
  second.signal(SIGTERM);
  EXPECT_EQ(planner.wait(30s), 0);
  EXPECT_EQ(second.wait(30s), 0);
  const nlohmann::json stopped = planner.waitForLog(isEvent("stopped"), 1s);
  ASSERT_FALSE(stopped.is_null());
  EXPECT_EQ(stopped["upstream_lost"].get<int>(), 2);  // the graph's writer and the plan's
}

// cairn bringup (every component on one participant) with the foreign participant present:
// after the schedule, its writers write nothing more; none of them may be reported lost (with
// AUTOMATIC liveliness each was, 2 s after its last sample, and came back "alive" whenever the
// foreign participant announced itself).
TEST(LivelinessTest, BringupReportsNoFalseLossWithAForeignParticipant) {
  if (testing::binDir().empty()) GTEST_SKIP() << "CAIRN_BIN_DIR is not set (run through ctest)";
  const std::string dir = testing::tempDir("liveliness_bringup");
  ForeignParticipant foreign(kDomain + 1);
  const nlohmann::json config = {
      {"dds",
       {{"domain_id", kDomain + 1},
        {"participant_profile", "cairn_loopback"},
        {"topic_prefix", testing::testPrefix()}}},
      {"perception", {{"fitter", {{"iterations", 100}}}, {"support", {{"samples", 40}}}}}};
  const std::string config_path = dir + "/bringup.config.json";
  std::ofstream(config_path) << config.dump(2);
  const std::string scene = testing::writeTestScene(dir);
  const std::string components_log = dir + "/components.log";
  Process bringup(bin("cairn"),
                  {"bringup", config_path, "--pcd", scene, "--keep-running", "--log",
                   components_log},
                  dir + "/bringup.log");
  auto schedulePrinted = [&] {
    std::ifstream in(bringup.logPath() + ".out");
    const std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return out.find("grasp schedule scene ") != std::string::npos;
  };
  ASSERT_TRUE(testing::waitUntil(schedulePrinted, 300s)) << "no schedule; see " << dir;
  // Quiet writers for two leases and more.
  std::this_thread::sleep_for(5s);
  bringup.signal(SIGTERM);
  EXPECT_EQ(bringup.wait(30s), 0) << "see " << dir;
  std::ifstream in(components_log);
  int lost = 0;
  int alive = 0;
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object()) continue;
    if (j.value("event", "") == "upstream_lost") ++lost;
    if (j.value("event", "") == "upstream_alive") ++alive;
  }
  EXPECT_EQ(lost, 0) << "false alarm; see " << components_log;
  EXPECT_EQ(alive, 3) << "the graph writer for reasoning and planner, the plan writer for "
                         "planner, once each; see "
                      << components_log;
}

}  // namespace
}  // namespace cairn::dds
