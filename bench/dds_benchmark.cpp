// DDS benchmark (issue 7).
//
// 1. Latency of the support-graph topic (BM_GraphLatency): a graph of 2, 16 and 64 objects
//    (boxes in stacks of four, full 10x10 covariances (55 values each on the wire: the upper
//    triangle), m = 200 sampled scenes with their per-sample edges) goes the components' way:
//    the wire type (SupportGraphWireType) writes it straight into the CDR payload -> cairn
//    Writer -> Fast DDS -> cairn Reader -> the wire type reads it straight into a graph with
//    fromMsg's validation, one way, writer and reader in two participants of this process (the
//    reader holds the graph it got until the arrival is recorded; the wire type reads a later
//    sample into a graph no one holds any more, as in cairn-reasoning), with the components'
//    QoS (RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1).
//    Transports: shared memory (profile cairn_loopback; Fast DDS picks SHM between participants
//    of one host) and UDP (profile cairn_udp, loopback UDPv4 only). Intra-process delivery is
//    switched off so the samples really cross the transport. Interleaved with it, sample by
//    sample: the generated message alone (a prepared message written, nothing converted), which
//    separates DDS + IDL serialization from cairn's conversion and validation, and a raw Fast
//    DDS writer of an opaque byte payload of the same serialized size (no conversion, no
//    validation, a memcpy serializer): the floor. The summary prints cairn / raw per size and
//    transport (goal <= 1.2). BM_GraphConversion times the parts (toMsg and fromMsg, each into new and
//    into kept objects, CDR serialize, CDR deserialize, the wire type each way) without DDS.
// 2. Cloud in -> plan out for the example scene (examples/scene.pcd): a PointCloud2 sample
//    written on the cloud topic, cairn-perception and cairn-reasoning running in this process
//    (each its own participant, default fitter and m = 200), until the plan arrives; with the
//    paper's posterior (Arg 0) and the standing one (Arg 1, the default), side by side.
//
// All latencies are wall-clock (steady_clock) per iteration (UseManualTime): one sample in
// flight at a time; the writer waits for the reader's callback before the next write. The
// summary's ratios are of the medians: other work on the machine moves the means.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <unistd.h>
#include <vector>

#include "cairn/components/log.h"
#include "cairn/components/perception_component.h"
#include "cairn/components/reasoning_component.h"
#include "cairn/dds/cloud_conversion.h"
#include "cairn/dds/graph_conversion.h"
#include "cairn/dds/graph_wire.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/plan_conversion.h"
#include "cairn/perception/pcd_io.h"
#include "cairn_msgs/msg/RemovalPlanPubSubTypes.h"
#include "cairn_msgs/msg/SupportGraphPubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"

#ifndef CAIRN_SOURCE_DIR
#define CAIRN_SOURCE_DIR "."
#endif

namespace cairn::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// ------------------------------------------------------------------------------------------
// A raw payload type: an opaque byte string, serialized by memcpy (a 4-byte CDR encapsulation
// header, then the bytes). The floor that any typed message of the same size pays.
struct RawBytes {
  std::vector<unsigned char> bytes;
};

class RawBytesPubSubType : public fdds::TopicDataType {
 public:
  using type = RawBytes;
  static constexpr std::uint32_t kMaxBytes = 8u << 20;
  RawBytesPubSubType() {
    setName("cairn_bench::RawBytes");
    m_typeSize = kMaxBytes + 8;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& b = static_cast<RawBytes*>(data)->bytes;
    if (b.size() + 4 > payload->max_size) return false;
    payload->data[0] = 0;
    payload->data[1] = 1;  // CDR_LE
    payload->data[2] = payload->data[3] = 0;
    std::memcpy(payload->data + 4, b.data(), b.size());
    payload->length = static_cast<std::uint32_t>(b.size() + 4);
    payload->encapsulation = CDR_LE;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto& b = static_cast<RawBytes*>(data)->bytes;
    if (payload->length < 4) return false;
    b.assign(payload->data + 4, payload->data + payload->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<RawBytes*>(data)->bytes.size() + 4); };
  }
  void* createData() override { return new RawBytes(); }
  void deleteData(void* data) override { delete static_cast<RawBytes*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

// ------------------------------------------------------------------------------------------
void disableIntraprocessDelivery() {
  static std::once_flag once;
  std::call_once(once, [] {
    eprosima::fastrtps::LibrarySettingsAttributes att;
    att.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(att);
  });
}

const char* kTransportProfile[] = {"cairn_loopback", "cairn_udp"};
const char* kTransportName[] = {"shm", "udp"};

DdsSettings benchSettings(int transport) {
  disableIntraprocessDelivery();
  DdsSettings s;
  s.domain_id = 170 + transport;
  s.participant_profile = kTransportProfile[transport];
  s.topic_prefix = "bench_" + std::to_string(::getpid());
  return s;
}

// One writer and one reader participant per transport, kept for the whole run: Fast DDS numbers
// the participants of a process on, and with the loopback-only UDP profile the fourth pair made
// in one process (participant ids 6 and 7) did not discover each other within 60 s, not yet
// understood (see docs/dds.md); so the cases share the pairs and differ by topic.
struct Pair {
  std::unique_ptr<Participant> pub, sub;
};
Pair& participants(int transport, bool create = true) {
  static Pair pairs[2];
  Pair& p = pairs[transport];
  if (create && !p.pub) {
    const DdsSettings s = benchSettings(transport);
    p.pub = std::make_unique<Participant>(s, std::string("bench-writer-") + kTransportName[transport]);
    p.sub = std::make_unique<Participant>(s, std::string("bench-reader-") + kTransportName[transport]);
  }
  return p;
}

// A support graph of `n` box objects in stacks of four, m = 200 sampled scenes.
reasoning::SupportGraph benchGraph(int n) {
  reasoning::SupportGraph g;
  perception::ProbabilisticScene& s = g.scene;
  s.table.normal = Eigen::Vector3d(0, -1, 0);
  s.table.offset = 0.7;
  s.gravity = Eigen::Vector3d(0, 9.81, 0);
  s.source = "benchmark";
  for (int k = 0; k < n; ++k) {
    const int id = k + 2;
    Eigen::VectorXd mean(10);
    mean << 0.2 * (k / 4), 0.65 - 0.1 * (k % 4), 1.0, 1, 0, 0, 0, 0.1, 0.1, 0.1;
    perception::TypeGaussian box;
    box.type = PrimitiveType::kBox;
    box.mean = mean;
    Eigen::MatrixXd a = Eigen::MatrixXd::Random(10, 10) * 1e-3;
    box.covariance = a * a.transpose() + Eigen::MatrixXd::Identity(10, 10) * 1e-6;
    perception::ObjectDistribution o;
    o.id = id;
    o.point_count = 500;
    o.fit = true;
    o.distribution =
        perception::PrimitiveDistribution({1.0, 0.0, 0.0}, {box, std::nullopt, std::nullopt});
    s.objects.push_back(o);
    g.objects.push_back(id);
  }
  g.samples = 200;
  g.seed = 1;
  std::vector<std::pair<int, int>> edges;
  for (int k = 0; k < n; ++k) {
    edges.emplace_back(k % 4 == 0 ? kTableId : k + 1, k + 2);
  }
  std::sort(edges.begin(), edges.end());
  for (const auto& [a, b] : edges) g.edges.push_back({a, b, 1.0, g.samples});
  g.setSampleEdges(std::vector<std::vector<std::pair<int, int>>>(g.samples, edges));
  return g;
}

// One sample in flight: the callback stores the arrival time and wakes the benchmark thread.
struct Arrivals {
  std::mutex mutex;
  std::condition_variable cv;
  std::uint64_t count = 0;
  Clock::time_point last;
  void arrived() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++count;
      last = Clock::now();
    }
    cv.notify_all();
  }
  // Waits for arrival number `n`; its time, or nullopt after `timeout`.
  std::optional<Clock::time_point> waitFor(std::uint64_t n, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex);
    if (!cv.wait_for(lock, timeout, [&] { return count >= n; })) return std::nullopt;
    return last;
  }
};

// Mean latency per (kind, transport, objects), for the summary.
struct Key {
  std::string kind;
  int transport;
  int objects;
  bool operator<(const Key& o) const {
    return std::tie(kind, transport, objects) < std::tie(o.kind, o.transport, o.objects);
  }
};
// Per case: the mean and the median one-way latency (s; the median is what the summary's ratios
// use: on a loaded machine the mean follows the other load) and the sample's bytes.
struct Result {
  double mean = 0.0;
  double median = 0.0;
  std::size_t bytes = 0;
};
std::map<Key, Result>& results() {
  static std::map<Key, Result> r;
  return r;
}

Result summarize(std::vector<double> seconds, std::size_t bytes) {
  Result r;
  r.bytes = bytes;
  if (seconds.empty()) return r;
  double total = 0.0;
  for (double t : seconds) total += t;
  r.mean = total / static_cast<double>(seconds.size());
  std::nth_element(seconds.begin(), seconds.begin() + seconds.size() / 2, seconds.end());
  r.median = seconds[seconds.size() / 2];
  return r;
}

std::size_t serializedSize(cairn_msgs::msg::SupportGraph& msg) {
  cairn_msgs::msg::SupportGraphPubSubType t;
  return t.getSerializedSizeProvider(&msg)();
}

// One topic of the latency benchmark: a writer and a reader of PubSubType's messages on the
// transport's two participants, one sample in flight at a time.
template <class PubSubType>
class Channel {
 public:
  using Message = typename PubSubType::type;
  // `on_sample` runs in the reader's callback before the arrival is recorded; what it returns
  // (what the reader made of the sample) is dropped after it, as a component keeps the graph
  // it received (cairn-reasoning holds it for the plans of its scene): freeing it is not on
  // the way from the writer to the reader's result.
  using OnSample = std::function<std::shared_ptr<void>(Message&&)>;
  // `make_type` makes the type of each end (a participant registers one type per name).
  using MakeType = std::function<std::unique_ptr<PubSubType>()>;
  Channel(int transport, const std::string& name, OnSample on_sample,
          const MakeType& make_type = [] { return std::make_unique<PubSubType>(); })
      : reader_(*participants(transport).sub, participants(transport).pub->settings().topic(name),
                kResultReaderProfile,
                [this, on = std::move(on_sample)](Message&& m, const SampleMeta&) {
                  std::shared_ptr<void> made = on(std::move(m));
                  arrivals_.arrived();
                },
                {}, make_type()),
        writer_(*participants(transport).pub, participants(transport).pub->settings().topic(name),
                kResultWriterProfile, {}, make_type()) {}
  bool matched() { return writer_.waitForMatched(1, 60s) && reader_.waitForMatched(1, 60s); }
  // Times `prepare()` (which returns the message to write), the write and the delivery up to the
  // end of the reader's callback: the one-way latency in s, or nullopt when the sample is lost.
  template <class Prepare>
  std::optional<double> send(Prepare&& prepare) {
    const auto t0 = Clock::now();
    writer_.write(prepare());
    const auto t1 = arrivals_.waitFor(++sent_, 30s);
    if (!t1) return std::nullopt;
    return std::chrono::duration<double>(*t1 - t0).count();
  }

 private:
  Arrivals arrivals_;
  Reader<PubSubType> reader_;
  Writer<PubSubType> writer_;
  std::uint64_t sent_ = 0;
};

// The three paths of one graph size over one transport, interleaved: every iteration sends one
// sample on each, in an order that rotates with the iteration, so that the machine's changing
// load (other processes, the host) falls on all three alike and their ratios come from the same
// seconds. Measured one after another, a minute apart, the raw floor alone moved by 0.4x.
//   cairn:   the components' path: the graph written by the wire type (SupportGraphWireType,
//            graph_wire.h: straight from the SupportGraph into the payload, as cairn-perception
//            does) and read by it straight into a graph with fromMsg's validation (as
//            cairn-reasoning does; into the storage of an earlier graph no one holds);
//   message: a prepared generated message written, the received one not converted (DDS plus
//            the generated type's CDR; registered under a benchmark-local type name, since
//            the cairn path's wire type has the generated type's name in the same
//            participants);
//   raw:     an opaque byte string of the same serialized size (memcpy serializer): the floor.
// The iteration time is the sum of the three; the summary prints the medians and ratios.
void BM_GraphLatency(benchmark::State& state) {
  const int transport = static_cast<int>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  const reasoning::SupportGraph graph = benchGraph(n);
  MessageHeader header;
  header.source = "benchmark";
  cairn_msgs::msg::SupportGraph probe = toMsg(graph, header);
  const std::size_t bytes = serializedSize(probe);
  RawBytes raw;
  raw.bytes.assign(bytes - 4, 0x5a);  // the same payload length with its 4-byte header
  std::size_t rejected = 0;
  const std::string suffix = "_" + std::to_string(n);
  Channel<SupportGraphWireType> cairn_path(
      transport, "graph_c" + suffix, [&](GraphWireSample&& m) -> std::shared_ptr<void> {
        // Taken, as cairn-reasoning keeps it (until the arrival is recorded here).
        std::shared_ptr<GraphMessage> graph = std::move(m.graph());
        if (!graph) {
          ++rejected;
          return nullptr;
        }
        benchmark::DoNotOptimize(graph->graph.edges.data());
        return graph;
      });
  Channel<cairn_msgs::msg::SupportGraphPubSubType> message_path(
      transport, "graph_m" + suffix,
      [](cairn_msgs::msg::SupportGraph&& m) -> std::shared_ptr<void> {
        benchmark::DoNotOptimize(m.objects().data());
        return nullptr;
      },
      [] {
        auto type = std::make_unique<cairn_msgs::msg::SupportGraphPubSubType>();
        type->setName("cairn_bench::SupportGraph_");
        return type;
      });
  Channel<RawBytesPubSubType> raw_path(transport, "raw" + suffix,
                                       [](RawBytes&& m) -> std::shared_ptr<void> {
                                         benchmark::DoNotOptimize(m.bytes.data());
                                         return nullptr;
                                       });
  if (!cairn_path.matched() || !message_path.matched() || !raw_path.matched()) {
    state.SkipWithError("writers and readers did not match");
    return;
  }
  GraphWireSample sent;
  std::uint64_t seq = 0;
  std::array<std::vector<double>, 3> times;  // cairn, message, raw
  for (auto _ : state) {
    ++seq;
    double total = 0.0;
    for (std::uint64_t j = 0; j < 3; ++j) {
      const int kind = static_cast<int>((seq + j) % 3);
      std::optional<double> dt;
      if (kind == 0) {
        header.scene_seq = seq;
        header.stamp_ns = nowNanoseconds();
        dt = cairn_path.send([&]() -> const GraphWireSample& {
          sent.set(graph, header);
          return sent;
        });
      } else if (kind == 1) {
        dt = message_path.send([&]() -> const cairn_msgs::msg::SupportGraph& {
          probe.header().scene_seq(seq);
          return probe;
        });
      } else {
        dt = raw_path.send([&]() -> const RawBytes& {
          raw.bytes[0] = static_cast<unsigned char>(seq);
          return raw;
        });
      }
      if (!dt) {
        state.SkipWithError("sample lost");
        return;
      }
      times[kind].push_back(*dt);
      total += *dt;
    }
    state.SetIterationTime(total);
  }
  if (rejected) state.SkipWithError("the reader rejected samples");
  state.counters["bytes"] = static_cast<double>(bytes);
  state.SetLabel(std::string(kTransportName[transport]) + ", " + std::to_string(n) +
                 " objects: cairn + message + raw");
  const char* kinds[] = {"cairn", "message", "raw"};
  for (int k = 0; k < 3; ++k) results()[{kinds[k], transport, n}] = summarize(times[k], bytes);
}

// Where the time goes, without DDS: cairn's conversion each way and the generated type's CDR
// serialization each way, for the same graphs.
void BM_GraphConversion(benchmark::State& state) {
  const int part = static_cast<int>(state.range(0));
  const reasoning::SupportGraph graph = benchGraph(static_cast<int>(state.range(1)));
  MessageHeader header;
  cairn_msgs::msg::SupportGraph msg = toMsg(graph, header);
  cairn_msgs::msg::SupportGraphPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  type.serialize(&msg, &payload);
  // Part 4: the PrimitiveDistribution constructions alone (perception/: its validation of
  // each Gaussian, including the covariance's positive semi-definiteness, and the sampling
  // factor), from prepared arguments. The constructor takes the Gaussians by value: here they
  // are copied into it (two allocations each), fromMsg moves them in.
  std::vector<std::pair<std::array<double, kPrimitiveTypeCount>,
                        std::array<std::optional<perception::TypeGaussian>, kPrimitiveTypeCount>>>
      distributions;
  for (const perception::ObjectDistribution& o : graph.scene.objects) {
    std::array<std::optional<perception::TypeGaussian>, kPrimitiveTypeCount> g;
    for (int t = 0; t < kPrimitiveTypeCount; ++t) {
      g[t] = o.distribution.gaussian(static_cast<PrimitiveType>(t));
    }
    distributions.emplace_back(o.distribution.probabilities(), std::move(g));
  }
  cairn_msgs::msg::SupportGraph kept_msg = msg;
  GraphMessage kept_graph = fromMsg(msg, MessageLimits{});
  SupportGraphWireType wire;
  GraphWireSample wire_sample;
  eprosima::fastrtps::rtps::SerializedPayload_t wire_payload(payload.max_size);
  GraphWireScratch scratch;
  for (auto _ : state) {
    switch (part) {
      case 7:
        wire_sample.set(graph, header);
        wire.serialize(&wire_sample, &wire_payload);
        benchmark::DoNotOptimize(wire_payload.data);
        break;
      case 8: {
        GraphMessage g;
        readGraphWire(payload.data, payload.length, MessageLimits{}, &g, &scratch);
        benchmark::DoNotOptimize(g);
        break;
      }
      case 9:
        readGraphWire(payload.data, payload.length, MessageLimits{}, &kept_graph, &scratch);
        benchmark::DoNotOptimize(kept_graph);
        break;
      case 5:
        toMsg(graph, header, &kept_msg);
        benchmark::DoNotOptimize(kept_msg);
        break;
      case 6:
        fromMsg(msg, MessageLimits{}, &kept_graph);
        benchmark::DoNotOptimize(kept_graph);
        break;
      case 4:
        for (const auto& [p, g] : distributions) {
          perception::PrimitiveDistribution d(p, g);
          benchmark::DoNotOptimize(d);
        }
        break;
      case 0:
        benchmark::DoNotOptimize(toMsg(graph, header));
        break;
      case 1:
        benchmark::DoNotOptimize(fromMsg(msg, MessageLimits{}));
        break;
      case 2: {
        eprosima::fastrtps::rtps::SerializedPayload_t p(type.getSerializedSizeProvider(&msg)());
        type.serialize(&msg, &p);
        benchmark::DoNotOptimize(p.data);
        break;
      }
      default: {
        cairn_msgs::msg::SupportGraph out;
        type.deserialize(&payload, &out);
        benchmark::DoNotOptimize(out);
      }
    }
  }
  static const char* kPart[] = {"toMsg, a new message",
                                "fromMsg (validation), a new graph (the components' path)",
                                "CDR serialize",
                                "CDR deserialize",
                                "PrimitiveDistribution constructions, Gaussians copied in (perception/)",
                                "toMsg into a kept message (the components' path)",
                                "fromMsg (validation) into a kept graph",
                                "wire type: set + serialize (the components' writer)",
                                "wire type: read + validation, a new graph",
                                "wire type: read + validation into a kept graph (the components')"};
  state.SetLabel(kPart[part]);
}
BENCHMARK(BM_GraphConversion)
    ->ArgsProduct({{0, 5, 1, 6, 4, 2, 3, 7, 8, 9}, {2, 16, 64}})
    ->ArgNames({"part", "objects"})
    ->Unit(benchmark::kMicrosecond);

void graphArgs(benchmark::internal::Benchmark* b) {
  for (int transport : {0, 1}) {
    for (int n : {2, 16, 64}) b->Args({transport, n});
  }
  b->ArgNames({"transport", "objects"})->UseManualTime()->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_GraphLatency)->Apply(graphArgs)->MinTime(3.0);

// Deletes the shared participants before Fast DDS's own statics go.
void closeParticipants() {
  for (int t : {0, 1}) {
    Pair& p = participants(t, false);
    p.sub.reset();
    p.pub.reset();
  }
}

// ------------------------------------------------------------------------------------------
void BM_ExampleSceneCloudToPlan(benchmark::State& state) {
  const std::string path = std::string(CAIRN_SOURCE_DIR) + "/examples/scene.pcd";
  if (!std::filesystem::is_regular_file(path)) {
    state.SkipWithError("examples/scene.pcd is missing");
    return;
  }
  const PointCloud cloud = perception::readPcd(path);
  DdsSettings s = benchSettings(0);
  s.domain_id = 172;  // its own domain: the components make their own participants
  std::ostringstream sink;  // the components' log lines
  components::Logger log_p("perception", &sink), log_r("reasoning", &sink);
  components::PerceptionComponentOptions po;
  po.dds = s;
  po.input.kind = components::PerceptionInput::Kind::kTopic;
  po.input.topic = s.topic(kCloudTopic);
  po.stats_period_s = 0;
  po.support.standing = state.range(0) != 0;  // 0: the paper's posterior (prob), 1: prob-rest
  components::ReasoningComponentOptions ro;
  ro.dds = s;
  ro.stats_period_s = 0;
  components::ReasoningComponent reasoning(ro, log_r);
  components::PerceptionComponent perception(po, log_p);
  reasoning.start();
  perception.start();

  Participant client(s, "bench-client");
  Arrivals plans;
  Reader<cairn_msgs::msg::RemovalPlanPubSubType> reader(
      client, s.topic(kPlanTopic), kResultReaderProfile,
      [&](cairn_msgs::msg::RemovalPlan&&, const SampleMeta&) { plans.arrived(); });
  Writer<sensor_msgs::msg::PointCloud2PubSubType> writer(client, s.topic(kCloudTopic),
                                                         kCloudWriterProfile);
  if (!writer.waitForMatched(1, 30s) || !reader.waitForMatched(1, 30s)) {
    state.SkipWithError("the components did not match");
    return;
  }
  MessageHeader header;
  header.source = path;
  std::uint64_t n = 0;
  std::vector<double> times;
  for (auto _ : state) {
    header.stamp_ns = nowNanoseconds();
    const auto t0 = Clock::now();
    writer.write(toMsg(cloud, header));
    const auto t1 = plans.waitFor(++n, 300s);
    if (!t1) {
      state.SkipWithError("no plan");
      break;
    }
    const double dt = std::chrono::duration<double>(*t1 - t0).count();
    times.push_back(dt);
    state.SetIterationTime(dt);
  }
  perception.stop();
  reasoning.stop();
  state.counters["points"] = static_cast<double>(cloud.points.size());
  state.SetLabel(std::string("examples/scene.pcd, shm, default fitter, m = 200, ") +
                 (po.support.standing ? "prob-rest" : "prob"));
  if (n) results()[{"e2e", static_cast<int>(state.range(0)), 0}] = summarize(times, 0);
}
BENCHMARK(BM_ExampleSceneCloudToPlan)->Arg(0)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(5);

void printSummary() {
  auto& r = results();
  if (r.empty()) return;
  std::cout << "\nsummary: one-way latency of the support-graph topic, cairn vs raw Fast DDS "
               "writer of the same size (goal: ratio <= 1.2)\n"
            << "  cairn: the wire type (graph -> payload -> graph with fromMsg's validation); "
               "message: the generated type alone; median (mean) us, ratios of the medians\n"
            << "  transport  objects     bytes        cairn (us)          raw (us)   ratio  "
               "     message (us)  ratio\n";
  auto cell = [](const Result& x) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%7.1f (%7.1f)", x.median * 1e6, x.mean * 1e6);
    return std::string(buf);
  };
  for (int t : {0, 1}) {
    for (int n : {2, 16, 64}) {
      auto c = r.find({"cairn", t, n});
      auto w = r.find({"raw", t, n});
      if (c == r.end() || w == r.end()) continue;
      std::cout << "  " << std::setw(9) << kTransportName[t] << "  " << std::setw(7) << n << "  "
                << std::setw(8) << c->second.bytes << "  " << std::setw(16) << cell(c->second)
                << "  " << std::setw(16) << cell(w->second) << "  " << std::fixed
                << std::setprecision(2) << std::setw(6) << c->second.median / w->second.median;
      auto m = r.find({"message", t, n});
      if (m != r.end()) {
        std::cout << "  " << std::setw(16) << cell(m->second) << "  " << std::setw(5)
                  << m->second.median / w->second.median;
      }
      std::cout << "\n";
    }
  }
  // The "transport" of an e2e key is the posterior: 0 prob, 1 prob-rest.
  const auto prob = r.find({"e2e", 0, 0});
  const auto rest = r.find({"e2e", 1, 0});
  for (auto e : {prob, rest}) {
    if (e == r.end()) continue;
    std::cout << "  example scene cloud in -> plan out, "
              << (e == prob ? "prob:     " : "prob-rest:") << std::fixed << std::setprecision(3)
              << " " << e->second.mean << " s (mean), " << e->second.median << " s (median)\n";
  }
  if (prob != r.end() && rest != r.end()) {
    std::cout << "  prob-rest / prob (medians): " << std::setprecision(2)
              << rest->second.median / prob->second.median << "\n";
  }
}

}  // namespace
}  // namespace cairn::dds

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  cairn::dds::closeParticipants();
  cairn::dds::printSummary();
  return 0;
}
