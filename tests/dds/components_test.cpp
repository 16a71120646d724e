// The DDS components as real processes on loopback (one domain id per test, so tests may run in
// parallel, and a topic prefix per test process, testing::testPrefix(), so that concurrent runs
// of the suite from other build trees on this host do not cross-talk): end to end, late joiners, a killed and restarted perception, malformed samples, and a
// ROS 2-style PointCloud2 publisher.
#include <gtest/gtest.h>
#include <signal.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <cstring>
#include <mutex>
#include <set>

#include "cairn/core/error.h"
#include "cairn/dds/cloud_conversion.h"
#include "cairn/dds/graph_conversion.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/plan_conversion.h"
#include "cairn_msgs/msg/RemovalPlanPubSubTypes.h"
#include "cairn_msgs/msg/SupportGraphPubSubTypes.h"
#include "cairn_msgs/msg/TaskRequestPubSubTypes.h"
#include "process_harness.h"
#include "raw_payload_type.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"

namespace cairn::dds {
namespace {

using namespace std::chrono_literals;
using testing::isEvent;
using testing::Process;
using testing::waitUntil;

constexpr auto kLong = 180s;  // generous: fitting on a loaded 2-core machine can be slow

// Fast but real settings for the perception processes.
std::vector<std::string> perceptionArgs(int domain, std::vector<std::string> extra) {
  std::vector<std::string> a = {"--domain",     std::to_string(domain), "--profile",
                                "cairn_loopback", "--prefix",        testing::testPrefix(),
                                "--iterations", "100",               "--samples",
                                "40"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::vector<std::string> reasoningArgs(int domain, std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {"--domain", std::to_string(domain), "--profile", "cairn_loopback",
                                "--prefix", testing::testPrefix()};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

std::string bin(const std::string& name) { return testing::binDir() + "/" + name; }

// A test subscriber on the graph and plan topics; keeps every valid sample.
class Observer {
 public:
  explicit Observer(int domain)
      : participant_(testing::loopbackSettings(domain), "test-observer"),
        graphs_(participant_, participant_.settings().topic(kGraphTopic), kResultReaderProfile,
                [this](cairn_msgs::msg::SupportGraph&& m, const SampleMeta&) {
                  try {
                    auto g = fromMsg(m, MessageLimits{});
                    std::lock_guard<std::mutex> lock(mutex_);
                    graphs_seen_.push_back(std::move(g));
                  } catch (const InputError&) {
                    // The malformed-sample test writes bad graphs: not ours to keep.
                  }
                }),
        plans_(participant_, participant_.settings().topic(kPlanTopic), kResultReaderProfile,
               [this](cairn_msgs::msg::RemovalPlan&& m, const SampleMeta&) {
                 try {
                   auto p = fromMsg(m, MessageLimits{});
                   std::lock_guard<std::mutex> lock(mutex_);
                   plans_seen_.push_back(std::move(p));
                 } catch (const InputError&) {
                   // Not a plan a component made (a throw here would end the process).
                 }
               }) {}

  std::vector<GraphMessage> graphs() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return graphs_seen_;
  }
  std::vector<PlanMessage> plans() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return plans_seen_;
  }
  bool waitForPlans(std::size_t n, std::chrono::milliseconds timeout) const {
    return waitUntil([&] { return plans().size() >= n; }, timeout);
  }
  bool waitForGraphs(std::size_t n, std::chrono::milliseconds timeout) const {
    return waitUntil([&] { return graphs().size() >= n; }, timeout);
  }
  Participant& participant() { return participant_; }

 private:
  Participant participant_;
  mutable std::mutex mutex_;
  std::vector<GraphMessage> graphs_seen_;
  std::vector<PlanMessage> plans_seen_;
  Reader<cairn_msgs::msg::SupportGraphPubSubType> graphs_;
  Reader<cairn_msgs::msg::RemovalPlanPubSubType> plans_;
};

class ComponentsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (testing::binDir().empty()) GTEST_SKIP() << "CAIRN_BIN_DIR is not set (run through ctest)";
    dir_ = testing::tempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  std::string log(const std::string& name) const { return dir_ + "/" + name + ".log"; }
  std::string dir_;
};

// 1. The example scene -> graph -> plan, received by a test subscriber.
TEST_F(ComponentsTest, EndToEndExampleSceneToPlan) {
  constexpr int kDomain = 101;
  const std::string scene = testing::exampleOrTestScene(dir_);
  Observer observer(kDomain);
  Process reasoning(bin("cairn-reasoning"), reasoningArgs(kDomain), log("reasoning"));
  Process perception(bin("cairn-perception"), perceptionArgs(kDomain, {"--pcd", scene}),
                     log("perception"));
  ASSERT_TRUE(observer.waitForPlans(1, kLong)) << "no plan; see " << dir_;
  // The graph and the plan come from different writers over different readers: under load the
  // plan may arrive first (the graph's first delivery lost and repaired, or its reader matched
  // later). Wait for the graph too rather than assume an order.
  ASSERT_TRUE(observer.waitForGraphs(1, kLong)) << "no graph; see " << dir_;
  const auto graphs = observer.graphs();
  const auto plans = observer.plans();
  ASSERT_EQ(graphs.size(), 1u);
  const GraphMessage& g = graphs[0];
  EXPECT_GE(g.graph.objects.size(), 2u);
  EXPECT_FALSE(g.graph.edges.empty());
  EXPECT_EQ(g.header.source, scene);
  const PlanMessage& p = plans[0];
  EXPECT_EQ(p.header.scene_seq, g.header.scene_seq);  // the plan is of that graph
  EXPECT_EQ(p.plan.task.kind, reasoning::RemovalTask::Kind::kClear);
  // Clearing removes every object the graph is about, each once.
  std::multiset<int> removed;
  for (const reasoning::RemovalStep& s : p.plan.steps) removed.insert(s.remove);
  EXPECT_EQ(std::vector<int>(removed.begin(), removed.end()), g.graph.objects);
  // Clean shutdown on SIGTERM / SIGINT, with the counters in the last line.
  perception.signal(SIGTERM);
  reasoning.signal(SIGINT);
  EXPECT_EQ(perception.wait(30s), 0);
  EXPECT_EQ(reasoning.wait(30s), 0);
  const auto stopped = reasoning.waitForLog(isEvent("stopped"), 1s);
  ASSERT_FALSE(stopped.is_null());
  EXPECT_EQ(stopped["plans_published"], 1);
  EXPECT_EQ(stopped["graphs_rejected"], 0);
}

// 2. A subscriber that joins after the graph and the plan were published receives both.
TEST_F(ComponentsTest, LateJoiningSubscriberReceivesTheLatestGraph) {
  constexpr int kDomain = 102;
  const std::string scene = testing::writeTestScene(dir_);
  Process reasoning(bin("cairn-reasoning"), reasoningArgs(kDomain), log("reasoning"));
  Process perception(bin("cairn-perception"), perceptionArgs(kDomain, {"--pcd", scene}),
                     log("perception"));
  const auto published = perception.waitForLog(isEvent("graph_published"), kLong);
  ASSERT_FALSE(published.is_null()) << "no graph published; see " << dir_;
  ASSERT_FALSE(reasoning.waitForLog(isEvent("plan_published"), kLong).is_null());
  Observer late(kDomain);  // joins now
  ASSERT_TRUE(late.waitForGraphs(1, 60s));
  ASSERT_TRUE(late.waitForPlans(1, 60s));
  EXPECT_EQ(late.graphs().size(), 1u);
  EXPECT_EQ(late.graphs()[0].header.scene_seq, published["scene_seq"].get<std::uint64_t>());
  EXPECT_EQ(late.plans()[0].header.scene_seq, published["scene_seq"].get<std::uint64_t>());
}

// 3. Perception is killed mid-run and restarted: reasoning keeps running, notices the loss,
//    plans the next graph, and never publishes a stale plan.
TEST_F(ComponentsTest, PerceptionKilledAndRestarted) {
  constexpr int kDomain = 103;
  const std::string scene = testing::writeTestScene(dir_);
  Observer observer(kDomain);
  Process reasoning(bin("cairn-reasoning"), reasoningArgs(kDomain), log("reasoning"));
  // A new scene from the same file every 2 s: a live perception stream.
  auto first = std::make_unique<Process>(
      bin("cairn-perception"), perceptionArgs(kDomain, {"--pcd", scene, "--rate", "0.5"}),
      log("perception1"));
  ASSERT_TRUE(observer.waitForPlans(2, kLong)) << "see " << dir_;
  first->signal(SIGKILL);
  EXPECT_EQ(first->wait(30s), 128 + SIGKILL);
  const std::size_t plans_before = observer.plans().size();
  std::uint64_t last_before = 0;
  for (const auto& p : observer.plans()) last_before = std::max(last_before, p.header.scene_seq);
  // The dead writer's liveliness lease (2 s) expires: reasoning reports the loss, keeps running.
  ASSERT_FALSE(reasoning.waitForLog(isEvent("upstream_lost"), 60s).is_null()) << "see " << dir_;
  EXPECT_TRUE(reasoning.running());

  Process second(bin("cairn-perception"),
                 perceptionArgs(kDomain, {"--pcd", scene, "--rate", "0.5"}), log("perception2"));
  ASSERT_TRUE(observer.waitForPlans(plans_before + 2, kLong)) << "see " << dir_;
  second.signal(SIGTERM);
  EXPECT_EQ(second.wait(30s), 0);
  EXPECT_TRUE(reasoning.running());

  // Nothing stale: plan sequence numbers strictly increase, each is a published graph's, and the
  // plans after the restart are of scenes newer than any before it. The published graphs: those
  // the observer received, and those reasoning logged as received (a graph written just before
  // the SIGKILL can reach reasoning and never the observer: its reliable repair died with the
  // writer), and those the perception processes logged as published.
  const auto plans = observer.plans();
  std::set<std::uint64_t> graph_seqs;
  for (const auto& g : observer.graphs()) graph_seqs.insert(g.header.scene_seq);
  for (const Process* p : {first.get(), &second, &reasoning}) {
    for (const auto& line : p->logLines()) {
      if (isEvent("graph_received")(line) || isEvent("graph_published")(line)) {
        graph_seqs.insert(line["scene_seq"].get<std::uint64_t>());
      }
    }
  }
  for (std::size_t i = 0; i < plans.size(); ++i) {
    EXPECT_EQ(graph_seqs.count(plans[i].header.scene_seq), 1u);
    if (i > 0) {
      EXPECT_GT(plans[i].header.scene_seq, plans[i - 1].header.scene_seq);
    }
  }
  EXPECT_GT(plans.back().header.scene_seq, last_before);
  reasoning.signal(SIGTERM);
  EXPECT_EQ(reasoning.wait(30s), 0);
  const auto stopped = reasoning.waitForLog(isEvent("stopped"), 1s);
  ASSERT_FALSE(stopped.is_null());
  EXPECT_GE(stopped["upstream_lost"].get<int>(), 1);
  // Every plan reasoning published reached the observer (a plan of perception's last graph can
  // arrive after the copy checked above was taken).
  const auto published = stopped["plans_published"].get<std::size_t>();
  EXPECT_TRUE(observer.waitForPlans(published, 10s)) << "see " << dir_;
  EXPECT_EQ(observer.plans().size(), published);
}

// A valid support graph of two boxes (2 under 3) made without perception.
reasoning::SupportGraph smallGraph() {
  reasoning::SupportGraph g;
  perception::ProbabilisticScene& s = g.scene;
  s.table.normal = Eigen::Vector3d(0, -1, 0);
  s.table.offset = 0.7;
  s.gravity = Eigen::Vector3d(0, 9.81, 0);
  for (int id : {2, 3}) {
    Eigen::VectorXd mean(10);
    mean << 0.0, 0.65 - 0.1 * (id - 2), 1.0, 1, 0, 0, 0, 0.1, 0.1, 0.1;
    perception::TypeGaussian box;
    box.type = PrimitiveType::kBox;
    box.mean = mean;
    box.covariance = Eigen::MatrixXd::Identity(10, 10) * 1e-6;
    perception::ObjectDistribution o;
    o.id = id;
    o.point_count = 500;
    o.fit = true;
    o.distribution =
        perception::PrimitiveDistribution({1.0, 0.0, 0.0}, {box, std::nullopt, std::nullopt});
    s.objects.push_back(o);
  }
  g.objects = {2, 3};
  g.samples = 2;
  g.seed = 1;
  g.edges = {{kTableId, 2, 1.0, 2}, {2, 3, 1.0, 2}};
  g.setSampleEdges({{{kTableId, 2}, {2, 3}}, {{kTableId, 2}, {2, 3}}});
  return g;
}

using RawGraphType = testing::RawPayloadType<cairn_msgs::msg::SupportGraphPubSubType>;
using testing::RawPayload;

MessageHeader headerOf(std::uint64_t seq) {
  MessageHeader h;
  h.stamp_ns = nowNanoseconds();
  h.scene_seq = seq;
  h.source = "test";
  return h;
}

// Writes each of `samples` (what its rejection must mention, the sample) one at a time, waiting
// until `process` has logged `event` once more (the readers keep only the latest sample:
// KEEP_LAST 1); then checks that the k-th `event` line's reason mentions the k-th needle.
template <class WriterT, class Sample>
void expectRejectedInTurn(WriterT& writer,
                          const std::vector<std::pair<std::string, Sample>>& samples,
                          const Process& process, const std::string& event) {
  int rejected = 0;
  for (const auto& [needle, sample] : samples) {
    ASSERT_TRUE(writer.write(sample));
    ++rejected;
    ASSERT_TRUE(waitUntil([&] { return process.countEvent(event) == rejected; }, 60s)) << needle;
  }
  std::size_t k = 0;
  for (const auto& l : process.logLines()) {
    if (l.value("event", "") != event) continue;
    ASSERT_LT(k, samples.size());
    EXPECT_NE(l["reason"].get<std::string>().find(samples[k].first), std::string::npos)
        << l["reason"] << " should mention " << samples[k].first;
    ++k;
  }
}

// 4. Malformed graphs, requests and clouds are rejected with a reason and counted; the
//    components keep running and handle the next good sample.
TEST_F(ComponentsTest, MalformedSamplesAreRejectedAndCounted) {
  constexpr int kDomain = 104;
  Observer observer(kDomain);
  Process reasoning(bin("cairn-reasoning"), reasoningArgs(kDomain), log("reasoning"));
  Process perception(bin("cairn-perception"),
                     perceptionArgs(kDomain, {"--topic", "rt/" + testing::testPrefix() + "/cloud"}),
                     log("perception"));
  Participant& p = observer.participant();
  Writer<cairn_msgs::msg::SupportGraphPubSubType> graphs(p, p.settings().topic(kGraphTopic),
                                                         kResultWriterProfile);
  Writer<cairn_msgs::msg::TaskRequestPubSubType> requests(p, p.settings().topic(kRequestTopic),
                                                          kRequestWriterProfile);
  Writer<sensor_msgs::msg::PointCloud2PubSubType> clouds(p, p.settings().topic(kCloudTopic),
                                                         kCloudWriterProfile);
  ASSERT_TRUE(graphs.waitForMatched(1, 60s));
  ASSERT_TRUE(clouds.waitForMatched(1, 60s));

  const auto good = toMsg(smallGraph(), headerOf(1000));
  std::vector<std::pair<std::string, cairn_msgs::msg::SupportGraph>> bad;
  bad.emplace_back("not finite", good);
  bad.back().second.objects()[0].gaussians()[0].mean()[0] = std::nan("");
  bad.emplace_back("dimension", good);
  bad.back().second.objects()[1].gaussians()[0].dimension(8);
  bad.emplace_back("unknown supported id 7", good);
  bad.back().second.edges()[1].supported(7);
  bad.emplace_back("more than the limit", good);
  bad.back().second.samples(2'000'000);
  ASSERT_NO_FATAL_FAILURE(expectRejectedInTurn(graphs, bad, reasoning, "graph_rejected"));
  for (const auto& l : reasoning.logLines()) {
    if (l.value("event", "") == "graph_rejected") {
      EXPECT_FALSE(l.value("reason", "").empty());
    }
  }

  // A malformed request (unknown task code) is rejected, too.
  TaskRequest request;
  request.request_id = 9;
  auto bad_request = toMsg(request);
  bad_request.task(42);
  ASSERT_TRUE(requests.waitForMatched(1, 60s));
  ASSERT_TRUE(requests.write(bad_request));
  ASSERT_FALSE(reasoning.waitForLog(isEvent("request_rejected"), 60s).is_null());

  // Reasoning still works: the good graph gets its plan.
  ASSERT_TRUE(graphs.write(good));
  ASSERT_TRUE(observer.waitForPlans(1, 60s));
  EXPECT_EQ(observer.plans()[0].header.scene_seq, 1000u);
  // An older graph is stale: dropped and counted, no plan.
  ASSERT_TRUE(graphs.write(toMsg(smallGraph(), headerOf(999))));
  ASSERT_FALSE(reasoning.waitForLog(isEvent("graph_stale"), 60s).is_null());

  // Perception: a cloud whose data does not match its declared size is rejected.
  auto cloud = toMsg(testing::testSceneCloud(), headerOf(0));
  auto broken = cloud;
  broken.data().resize(broken.data().size() / 2);
  ASSERT_TRUE(clouds.write(broken));
  const auto cloud_rejected = perception.waitForLog(isEvent("cloud_rejected"), 60s);
  ASSERT_FALSE(cloud_rejected.is_null());
  EXPECT_NE(cloud_rejected["reason"].get<std::string>().find("data has"), std::string::npos);
  // ... and the next good cloud is processed.
  ASSERT_TRUE(clouds.write(cloud));
  ASSERT_FALSE(perception.waitForLog(isEvent("graph_published"), kLong).is_null())
      << "see " << dir_;
  EXPECT_TRUE(perception.running());
  EXPECT_TRUE(reasoning.running());

  reasoning.signal(SIGTERM);
  perception.signal(SIGTERM);
  ASSERT_EQ(reasoning.wait(30s), 0);
  ASSERT_EQ(perception.wait(30s), 0);
  const auto rs = reasoning.waitForLog(isEvent("stopped"), 1s);
  EXPECT_EQ(rs["graphs_rejected"], static_cast<int>(bad.size()));
  EXPECT_EQ(rs["requests_rejected"], 1);
  EXPECT_GE(rs["graphs_stale"].get<int>(), 1);
  const auto ps = perception.waitForLog(isEvent("stopped"), 1s);
  EXPECT_EQ(ps["clouds_rejected"], 1);
  EXPECT_EQ(ps["graphs_published"], 1);
}

// 4b. Payloads no type writes reach cairn-reasoning: on the graph topic (read with its wire type,
//     straight from the payload) truncated, XCDR2 and big-endian CDR; on the request topic (a
//     generated type behind GuardedType) XCDR2 and truncated. Each is logged with its reason
//     and counted; the next good graph is used.
TEST_F(ComponentsTest, ForeignPayloadsAreRejectedAndCounted) {
  constexpr int kDomain = 108;
  Process reasoning(bin("cairn-reasoning"), reasoningArgs(kDomain), log("reasoning"));
  Participant raw(testing::loopbackSettings(kDomain), "test-raw-graphs");
  Writer<RawGraphType> bytes(raw, raw.settings().topic(kGraphTopic), kResultWriterProfile);
  ASSERT_TRUE(bytes.waitForMatched(1, 60s));
  const auto good = toMsg(smallGraph(), headerOf(1000));
  cairn_msgs::msg::SupportGraphPubSubType generated;
  auto* data = const_cast<cairn_msgs::msg::SupportGraph*>(&good);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      generated.getSerializedSizeProvider(data)());
  ASSERT_TRUE(generated.serialize(data, &payload));
  const std::vector<unsigned char> full(payload.data, payload.data + payload.length);
  std::vector<std::pair<std::string, RawPayload>> foreign;
  foreign.push_back({"truncated", {{full.begin(), full.begin() + full.size() / 2}}});
  foreign.push_back({"(XCDR2 little-endian) is not supported", {full}});
  foreign.back().second.bytes[1] = 0x07;
  foreign.push_back({"(CDR big-endian) is not supported", {full}});
  foreign.back().second.bytes[1] = 0x00;
  ASSERT_NO_FATAL_FAILURE(expectRejectedInTurn(bytes, foreign, reasoning, "graph_rejected"));
  // The generated type's bytes, sent raw, are a good graph.
  ASSERT_TRUE(bytes.write(RawPayload{full}));
  const auto received = reasoning.waitForLog(isEvent("graph_received"), 60s);
  ASSERT_FALSE(received.is_null());
  EXPECT_EQ(received["scene_seq"], 1000);

  using RawRequestType = testing::RawPayloadType<cairn_msgs::msg::TaskRequestPubSubType>;
  Writer<RawRequestType> requests(raw, raw.settings().topic(kRequestTopic),
                                  kRequestWriterProfile);
  ASSERT_TRUE(requests.waitForMatched(1, 60s));
  cairn_msgs::msg::TaskRequest request;
  request.request_id(5);
  cairn_msgs::msg::TaskRequestPubSubType request_type;
  eprosima::fastrtps::rtps::SerializedPayload_t request_payload(request_type.m_typeSize);
  ASSERT_TRUE(request_type.serialize(&request, &request_payload));
  const std::vector<unsigned char> request_bytes(
      request_payload.data, request_payload.data + request_payload.length);
  std::vector<std::pair<std::string, RawPayload>> foreign_requests;
  foreign_requests.push_back({"(XCDR2 little-endian)", {request_bytes}});
  foreign_requests.back().second.bytes[1] = 0x07;
  foreign_requests.push_back(
      {"(truncated or malformed CDR)", {{request_bytes.begin(), request_bytes.begin() + 6}}});
  ASSERT_NO_FATAL_FAILURE(
      expectRejectedInTurn(requests, foreign_requests, reasoning, "request_rejected"));
  EXPECT_TRUE(reasoning.running());
  reasoning.signal(SIGTERM);
  ASSERT_EQ(reasoning.wait(30s), 0);
  const auto rs = reasoning.waitForLog(isEvent("stopped"), 1s);
  EXPECT_EQ(rs["graphs_rejected"], 3);
  EXPECT_EQ(rs["graphs_received"], 4);
  EXPECT_EQ(rs["requests_rejected"], 2);
  EXPECT_EQ(rs["requests_received"], 2);
}

// 6. A publisher with ROS 2's type and topic names (sensor_msgs/msg/PointCloud2 on
//    /camera/depth/points, sensor-data QoS: best effort, volatile, keep last 5) feeds perception.
TEST_F(ComponentsTest, Ros2PointCloud2PublisherFeedsPerception) {
  namespace fdds = eprosima::fastdds::dds;
  constexpr int kDomain = 105;
  const std::string ros_topic = "rt/camera/depth/points";
  Observer observer(kDomain);
  Process perception(bin("cairn-perception"), perceptionArgs(kDomain, {"--topic", ros_topic}),
                     log("perception"));
  // A plain Fast DDS writer, set up as rmw_fastrtps would for a ROS 2 sensor-data publisher.
  fdds::DomainParticipant* dp = observer.participant().get();
  fdds::TypeSupport type(new sensor_msgs::msg::PointCloud2PubSubType());
  ASSERT_EQ(type.get_type_name(), "sensor_msgs::msg::dds_::PointCloud2_");
  type.register_type(dp);
  fdds::Topic* topic = dp->create_topic(ros_topic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(topic, nullptr);
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 5;
  fdds::DataWriter* writer = observer.participant().publisher()->create_datawriter(topic, qos);
  ASSERT_NE(writer, nullptr);
  auto cloud = toMsg(testing::testSceneCloud(), headerOf(0));
  cloud.header().frame_id("camera_depth_optical_frame");
  // Best effort: publish until perception has taken one.
  ASSERT_TRUE(waitUntil(
      [&] {
        writer->write(&cloud);
        return perception.countEvent("graph_published") > 0 ||
               perception.countEvent("scene_failed") > 0;
      },
      kLong))
      << "see " << dir_;
  ASSERT_TRUE(observer.waitForGraphs(1, 60s));
  const GraphMessage g = observer.graphs()[0];
  EXPECT_EQ(g.header.source, ros_topic);
  EXPECT_EQ(g.header.frame_id, "camera_depth_optical_frame");
  EXPECT_EQ(g.graph.objects.size(), 3u);
  observer.participant().publisher()->delete_datawriter(writer);
  perception.signal(SIGTERM);
  EXPECT_EQ(perception.wait(30s), 0);
}

}  // namespace
}  // namespace cairn::dds
