#include "cairn/components/perception_component.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "cairn/core/error.h"
#include "cairn/dds/cloud_conversion.h"
#include "cairn/dds/graph_conversion.h"
#include "cairn/dds/graph_wire.h"
#include "cairn/dds/participant.h"
#include "cairn/components/socket_buffers.h"
#include "component_participant.h"
#include "component_worker.h"
#include "endpoint_logging.h"
#include "marker_writer.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "stats_period.h"

namespace cairn::components {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool PerceptionInput::isValid(std::string* why) const {
  auto fail = [why](const std::string& w) {
    if (why) *why = "perception.input: " + w;
    return false;
  };
  if (!(rate_hz >= 0.0) || !std::isfinite(rate_hz)) return fail("rate_hz must be >= 0");
  if (!(silence_timeout_s > 0.0)) return fail("silence_timeout_s must be > 0");
  switch (kind) {
    case Kind::kPcdFile:
      if (path.empty()) return fail("no PCD file given");
      if (!fs::is_regular_file(path)) return fail("'" + path + "' is not a file");
      return true;
    case Kind::kPcdDirectory:
      if (path.empty() || !fs::is_directory(path)) return fail("'" + path + "' is not a directory");
      if (!(rate_hz > 0.0)) return fail("a directory needs rate_hz > 0");
      return true;
    case Kind::kTopic:
      return true;
  }
  return true;
}

bool PerceptionComponentOptions::isValid(std::string* why) const {
  if (!dds.isValid(why) || !input.isValid(why)) return false;
  std::string w;
  if (!scene.isValid(&w)) {
    if (why) *why = "perception.scene: " + w;
    return false;
  }
  if (!fitter.isValid(&w)) {
    if (why) *why = "perception.fitter: " + w;
    return false;
  }
  if (!support.isValid(&w)) {
    if (why) *why = "perception.support: " + w;
    return false;
  }
  if (!(stats_period_s >= 0.0)) {
    if (why) *why = "perception.stats_period_s must be >= 0";
    return false;
  }
  return true;
}

namespace {

// One cloud waiting to be processed.
struct PendingCloud {
  PointCloud cloud;
  dds::MessageHeader header;  // stamp and frame of the cloud
  std::string source;
};

std::vector<std::string> pcdFiles(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".pcd") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

nlohmann::json countersJson(const PerceptionCounters& c) {
  return {{"clouds_received", c.clouds_received},   {"clouds_rejected", c.clouds_rejected},
          {"clouds_superseded", c.clouds_superseded}, {"scenes_failed", c.scenes_failed},
          {"graphs_published", c.graphs_published}, {"input_silences", c.input_silences},
          {"last_sequence", c.last_sequence},       {"clouds_lost", c.clouds_lost},
          {"datagrams_dropped", c.datagrams_dropped}};
}

}  // namespace

class PerceptionComponent::Impl {
 public:
  Impl(PerceptionComponentOptions options, const Logger& logger, dds::Participant* shared)
      : options_(std::move(options)), log_(logger) {
    std::string why;
    if (!options_.isValid(&why)) throw InputError(why);
    next_sequence_ =
        options_.first_sequence != 0
            ? options_.first_sequence
            : static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                             std::chrono::system_clock::now().time_since_epoch())
                                             .count());
    participant_ = &detail::componentParticipant(options_.dds, "cairn-perception", shared,
                                                 &own_participant_);
    dds::EndpointEvents writer_events =
        detail::loggedEndpointEvents(log_, "graph", "graph_subscribers");
    graph_writer_ = std::make_unique<dds::Writer<dds::SupportGraphWireType>>(
        *participant_, options_.dds.topic(dds::kGraphTopic), dds::kResultWriterProfile,
        writer_events);
    scene_markers_ = detail::MarkerWriter::make(*participant_, options_.dds,
                                                dds::kSceneMarkersTopic, options_.markers, log_);
    if (options_.input.kind == PerceptionInput::Kind::kTopic) {
      cloud_topic_ = options_.input.topic.empty() ? options_.dds.topic(dds::kCloudTopic)
                                                  : options_.input.topic;
      dds::EndpointEvents reader_events =
          detail::loggedEndpointEvents(log_, "cloud", "cloud_publishers");
      reader_events.sample_lost = [this](int total) { onCloudsLost(total); };
      reader_events.payload_refused = [this](const std::string& reason) { rejectCloud(reason); };
      cloud_reader_ = std::make_unique<dds::Reader<sensor_msgs::msg::PointCloud2PubSubType>>(
          *participant_, cloud_topic_, dds::kCloudReaderProfile,
          [this](sensor_msgs::msg::PointCloud2&& msg, const dds::SampleMeta&) { onCloud(msg); },
          reader_events);
    }
    if (own_participant_) logSocketBufferCaps(log_, *participant_);
    drops_at_start_ = udpDropsOfThisProcess();
    log_.info("started", {{"domain_id", options_.dds.domain_id},
                          {"graph_topic", options_.dds.topic(dds::kGraphTopic)},
                          {"input", inputDescription()},
                          {"first_sequence", next_sequence_},
                          {"security", options_.dds.security.enabled},
                          {"participant", participant_->name()}});
  }

  ~Impl() { stop(); }

  void start() {
    worker_.start([this] { run(); });
  }

  void stop() {
    worker_.stop(
        [this] {
          // Readers first: no callback may run into a half-destroyed component.
          cloud_reader_.reset();
        },
        [this] { log_.info("stopped", countersJson(counters_)); });
  }

  bool inputDone() const { return input_done_.load(); }

  PerceptionCounters counters() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return counters_;
  }

 private:
  std::string inputDescription() const {
    switch (options_.input.kind) {
      case PerceptionInput::Kind::kPcdFile:
        return "pcd " + options_.input.path;
      case PerceptionInput::Kind::kPcdDirectory:
        return "directory " + options_.input.path;
      case PerceptionInput::Kind::kTopic:
        return "topic " + cloud_topic_;
    }
    return "";
  }

  // Listener thread: a cloud sample that cannot be used (a payload the type refused, or one
  // that fails validation), counted and logged with the reason.
  void rejectCloud(const std::string& reason) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++counters_.clouds_received;
      ++counters_.clouds_rejected;
    }
    log_.warn("cloud_rejected", {{"reason", reason}, {"topic", cloud_topic_}});
  }

  // Listener thread: Fast DDS found `total` clouds missing so far (sequence gaps); the worker
  // logs them (checkLosses).
  void onCloudsLost(int total) {
    std::lock_guard<std::mutex> lock(mutex_);
    counters_.clouds_lost =
        std::max(counters_.clouds_lost, static_cast<std::uint64_t>(std::max(total, 0)));
  }

  // Worker thread, mutex_ held, at most once a second: the clouds lost since the last report
  // (`clouds_lost`), and the kernel's drops on this process's sockets (`datagrams_dropped`:
  // where a cloud too large for the receive buffer goes, even when no cloud arrives at all to
  // reveal a gap).
  void checkLosses(Clock::time_point now) {
    if (now < next_loss_check_) return;
    next_loss_check_ = now + std::chrono::seconds(1);
    if (counters_.clouds_lost > lost_logged_) {
      log_.warn("clouds_lost", {{"topic", cloud_topic_},
                                {"lost", counters_.clouds_lost - lost_logged_},
                                {"total", counters_.clouds_lost},
                                {"clouds_received", counters_.clouds_received}});
      lost_logged_ = counters_.clouds_lost;
    }
    const std::uint64_t drops = udpDropsOfThisProcess();
    if (drops <= drops_at_start_ + counters_.datagrams_dropped) return;
    const std::uint64_t total = drops - drops_at_start_;
    log_.warn("datagrams_dropped",
              {{"topic", cloud_topic_}, {"dropped", total - counters_.datagrams_dropped},
               {"total", total}, {"clouds_received", counters_.clouds_received},
               {"hint", "the kernel dropped datagrams of this process's UDP sockets (receive "
                        "buffer full): clouds are lost; raise net.core.rmem_max (docs/dds.md)"}});
    counters_.datagrams_dropped = total;
  }

  // Listener thread: validate, then put into the one-cloud slot (the latest wins).
  void onCloud(const sensor_msgs::msg::PointCloud2& msg) {
    PendingCloud pending;
    try {
      pending.cloud = dds::fromMsg(msg, options_.dds.limits, &pending.header);
    } catch (const InputError& e) {
      rejectCloud(e.what());
      return;
    }
    pending.source = cloud_topic_;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++counters_.clouds_received;
      if (slot_) ++counters_.clouds_superseded;
      slot_ = std::move(pending);
      last_cloud_ = Clock::now();
      if (silent_) {
        silent_ = false;
        log_.info("input_resumed", {{"topic", cloud_topic_}});
      }
    }
    cv_.notify_all();
  }

  // Worker thread.
  void run() {
    const auto period = options_.input.rate_hz > 0
                            ? std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(1.0 / options_.input.rate_hz))
                            : Clock::duration::zero();
    detail::StatsTimer stats(options_.stats_period_s);
    auto next_file = Clock::now();
    std::vector<std::string> files;
    std::size_t file_index = 0;
    bool exhausted = false;  // no further file will be read
    if (options_.input.kind == PerceptionInput::Kind::kPcdDirectory) {
      files = pcdFiles(options_.input.path);
      if (files.empty()) log_.warn("no_pcd_files", {{"directory", options_.input.path}});
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_cloud_ = Clock::now();
    }
    while (true) {
      std::optional<PendingCloud> cloud;
      std::string file;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        auto wake = std::min(stats.next(), Clock::now() + std::chrono::milliseconds(250));
        if (options_.input.kind != PerceptionInput::Kind::kTopic && !exhausted) {
          wake = std::min(wake, next_file);
        }
        cv_.wait_until(lock, wake, [&] { return worker_.stopping() || slot_.has_value(); });
        if (worker_.stopping()) break;
        const auto now = Clock::now();
        if (stats.due(now)) log_.info("stats", countersJson(counters_));
        if (options_.input.kind == PerceptionInput::Kind::kTopic) {
          checkLosses(now);
          if (slot_) {
            cloud = std::move(slot_);
            slot_.reset();
          } else if (!silent_ &&
                     now - last_cloud_ > std::chrono::duration<double>(
                                             options_.input.silence_timeout_s)) {
            silent_ = true;
            ++counters_.input_silences;
            log_.warn("input_silent", {{"topic", cloud_topic_},
                                       {"timeout_s", options_.input.silence_timeout_s}});
          }
        } else if (!exhausted && now >= next_file) {
          if (options_.input.kind == PerceptionInput::Kind::kPcdFile) {
            file = options_.input.path;
            if (period == Clock::duration::zero()) exhausted = true;
          } else if (file_index < files.size()) {
            file = files[file_index++];
            if (file_index == files.size()) {
              if (options_.input.loop) {
                file_index = 0;
              } else {
                exhausted = true;
              }
            }
          } else {
            exhausted = true;
          }
          next_file = now + period;
        }
      }
      if (cloud) process(std::move(*cloud));
      if (!file.empty()) processFile(file);
      if (exhausted && !input_done_) {
        input_done_ = true;
        log_.info("input_done", {{"input", inputDescription()}});
      }
    }
  }

  void processFile(const std::string& path) {
    perception::PointCloudScene scene;
    const auto t0 = Clock::now();
    try {
      scene = perception::loadScene(path, options_.scene);
    } catch (const InputError& e) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counters_.clouds_received;
        ++counters_.clouds_rejected;
      }
      log_.warn("cloud_rejected", {{"reason", e.what()}, {"file", path}});
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++counters_.clouds_received;
    }
    dds::MessageHeader header;
    header.stamp_ns = dds::nowNanoseconds();
    header.source = path;
    publishScene(std::move(scene), std::move(header), t0);
  }

  void process(PendingCloud pending) {
    const auto t0 = Clock::now();
    perception::PointCloudScene scene;
    try {
      scene = perception::makeScene(std::move(pending.cloud), pending.source, options_.scene);
    } catch (const InputError& e) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counters_.scenes_failed;
      }
      log_.warn("scene_failed", {{"reason", e.what()}, {"source", pending.source}});
      return;
    }
    pending.header.source = pending.source;
    publishScene(std::move(scene), std::move(pending.header), t0);
  }

  void publishScene(perception::PointCloudScene scene, dds::MessageHeader header,
                    Clock::time_point t0) {
    header.scene_seq = next_sequence_++;
    try {
      const perception::ProbabilisticScene fitted = perception::fitScene(scene, options_.fitter);
      const auto t1 = Clock::now();
      const reasoning::SupportGraph graph =
          reasoning::estimateSupportGraph(fitted, options_.support);
      const auto t2 = Clock::now();
      // Written straight from the graph into the payload (graph_wire.h: the generated
      // type's bytes); set() checks it as toMsg does.
      dds::GraphWireSample sample;
      sample.set(graph, header);
      if (!graph_writer_->write(sample)) {
        log_.error("graph_write_failed", {{"scene_seq", header.scene_seq}});
        return;
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counters_.graphs_published;
        counters_.last_sequence = header.scene_seq;
      }
      if (scene_markers_) {
        scene_markers_->publish([&] { return dds::sceneMarkers(graph, header, options_.markers); },
                                header.scene_seq);
      }
      log_.info("graph_published",
                {{"scene_seq", header.scene_seq},
                 {"source", header.source},
                 {"objects", graph.objects.size()},
                 {"edges", graph.edges.size()},
                 {"samples", graph.samples},
                 {"fit_s", std::chrono::duration<double>(t1 - t0).count()},
                 {"graph_s", std::chrono::duration<double>(t2 - t1).count()}});
    } catch (const InputError& e) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counters_.scenes_failed;
      }
      log_.warn("scene_failed",
                {{"reason", e.what()}, {"source", header.source}, {"scene_seq", header.scene_seq}});
    }
  }

  PerceptionComponentOptions options_;
  const Logger& log_;
  std::unique_ptr<dds::Participant> own_participant_;  // null on a shared participant
  dds::Participant* participant_ = nullptr;
  std::unique_ptr<dds::Writer<dds::SupportGraphWireType>> graph_writer_;
  std::unique_ptr<detail::MarkerWriter> scene_markers_;  // null: markers disabled
  std::unique_ptr<dds::Reader<sensor_msgs::msg::PointCloud2PubSubType>> cloud_reader_;
  std::string cloud_topic_;

  detail::ComponentWorker worker_;
  std::mutex& mutex_ = worker_.mutex();         // the component's state
  std::condition_variable& cv_ = worker_.cv();  // wakes the worker
  std::optional<PendingCloud> slot_;
  PerceptionCounters counters_;
  Clock::time_point last_cloud_ = Clock::now();
  bool silent_ = false;
  std::uint64_t drops_at_start_ = 0;        // udpDropsOfThisProcess() at the start
  std::uint64_t lost_logged_ = 0;           // clouds_lost at the last report
  Clock::time_point next_loss_check_ = Clock::now();
  std::atomic<bool> input_done_{false};
  std::uint64_t next_sequence_ = 1;  // worker thread only
};

PerceptionComponent::PerceptionComponent(PerceptionComponentOptions options, const Logger& logger)
    : impl_(std::make_unique<Impl>(std::move(options), logger, nullptr)) {}
PerceptionComponent::PerceptionComponent(PerceptionComponentOptions options, const Logger& logger,
                                         dds::Participant& participant)
    : impl_(std::make_unique<Impl>(std::move(options), logger, &participant)) {}
PerceptionComponent::~PerceptionComponent() = default;
void PerceptionComponent::start() { impl_->start(); }
void PerceptionComponent::stop() { impl_->stop(); }
bool PerceptionComponent::inputDone() const { return impl_->inputDone(); }
PerceptionCounters PerceptionComponent::counters() const { return impl_->counters(); }

}  // namespace cairn::components
