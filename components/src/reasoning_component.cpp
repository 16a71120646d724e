#include "cairn/components/reasoning_component.h"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "cairn/core/error.h"
#include "cairn/dds/graph_conversion.h"
#include "cairn/dds/graph_wire.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/plan_conversion.h"
#include "cairn/components/socket_buffers.h"
#include "cairn/reasoning/equilibrium_model.h"
#include "cairn_msgs/msg/RemovalPlanPubSubTypes.h"
#include "cairn_msgs/msg/TaskRequestPubSubTypes.h"
#include "component_participant.h"
#include "component_worker.h"
#include "endpoint_logging.h"
#include "marker_writer.h"
#include "stats_period.h"
#include "upstream_liveliness.h"

namespace cairn::components {

using Clock = std::chrono::steady_clock;

bool ReasoningComponentOptions::isValid(std::string* why) const {
  if (!dds.isValid(why)) return false;
  std::string w;
  if (!planner.isValid(&w)) {
    if (why) *why = "reasoning.planner: " + w;
    return false;
  }
  if (model != "support-edges" && model != "equilibrium") {
    if (why) *why = "reasoning.model: '" + model + "' (support-edges, equilibrium)";
    return false;
  }
  if (default_task && default_task->kind == reasoning::RemovalTask::Kind::kRetrieve &&
      default_task->target <= kTableId) {
    if (why) *why = "reasoning.task: a retrieval needs a target id >= 2";
    return false;
  }
  if (!(stats_period_s >= 0.0)) {
    if (why) *why = "reasoning.stats_period_s must be >= 0";
    return false;
  }
  return true;
}

namespace {

nlohmann::json countersJson(const ReasoningCounters& c) {
  return {{"graphs_received", c.graphs_received},   {"graphs_rejected", c.graphs_rejected},
          {"graphs_stale", c.graphs_stale},         {"requests_received", c.requests_received},
          {"requests_rejected", c.requests_rejected}, {"requests_stale", c.requests_stale},
          {"plans_published", c.plans_published},   {"plans_failed", c.plans_failed},
          {"plans_superseded", c.plans_superseded}, {"upstream_lost", c.upstream_lost},
          {"deadline_missed", c.deadline_missed},   {"last_sequence", c.last_sequence}};
}

nlohmann::json taskJson(const reasoning::RemovalTask& t) {
  if (t.kind == reasoning::RemovalTask::Kind::kClear) return {{"kind", "clear"}};
  return {{"kind", "retrieve"}, {"target", t.target}};
}

// One plan to make: this request on this graph.
struct Job {
  std::shared_ptr<const dds::GraphMessage> graph;
  dds::TaskRequest request;
};

}  // namespace

class ReasoningComponent::Impl {
 public:
  Impl(ReasoningComponentOptions options, const Logger& logger, dds::Participant* shared)
      : options_(std::move(options)), log_(logger) {
    std::string why;
    if (!options_.isValid(&why)) throw InputError(why);
    if (options_.default_task) {
      dds::TaskRequest standing;
      standing.task = *options_.default_task;
      standing_ = standing;
    }
    participant_ = &detail::componentParticipant(options_.dds, "cairn-reasoning", shared,
                                                 &own_participant_);
    dds::EndpointEvents plan_events =
        detail::loggedEndpointEvents(log_, "plan", "plan_subscribers");
    plan_writer_ = std::make_unique<dds::Writer<cairn_msgs::msg::RemovalPlanPubSubType>>(
        *participant_, options_.dds.topic(dds::kPlanTopic), dds::kResultWriterProfile, plan_events);
    plan_markers_ = detail::MarkerWriter::make(*participant_, options_.dds, dds::kPlanMarkersTopic,
                                               options_.markers, log_);

    dds::EndpointEvents graph_events =
        detail::loggedEndpointEvents(log_, "graph", "graph_publishers");
    graph_events.liveliness = [this](int alive, int not_alive) { onLiveliness(alive, not_alive); };
    graph_events.deadline_missed = [this](int total) { onDeadlineMissed(total); };
    // The wire type reads each graph straight from its payload, with fromMsg's checks.
    graph_reader_ = std::make_unique<dds::Reader<dds::SupportGraphWireType>>(
        *participant_, options_.dds.topic(dds::kGraphTopic), dds::kResultReaderProfile,
        [this](dds::GraphWireSample&& sample, const dds::SampleMeta&) { onGraph(sample); },
        graph_events, std::make_unique<dds::SupportGraphWireType>(options_.dds.limits));
    dds::EndpointEvents request_events = detail::loggedEndpointEvents(log_, "request", "");
    request_events.payload_refused = [this](const std::string& reason) {
      rejectRequest(reason, nlohmann::json::object());
    };
    request_reader_ = std::make_unique<dds::Reader<cairn_msgs::msg::TaskRequestPubSubType>>(
        *participant_, options_.dds.topic(dds::kRequestTopic), dds::kRequestReaderProfile,
        [this](cairn_msgs::msg::TaskRequest&& msg, const dds::SampleMeta&) { onRequest(msg); },
        request_events);
    if (own_participant_) logSocketBufferCaps(log_, *participant_);
    log_.info("started", {{"domain_id", options_.dds.domain_id},
                          {"graph_topic", options_.dds.topic(dds::kGraphTopic)},
                          {"plan_topic", options_.dds.topic(dds::kPlanTopic)},
                          {"request_topic", options_.dds.topic(dds::kRequestTopic)},
                          {"model", options_.model},
                          {"default_task", options_.default_task ? taskJson(*options_.default_task)
                                                                 : nlohmann::json()},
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
          graph_reader_.reset();
          request_reader_.reset();
        },
        [this] { log_.info("stopped", countersJson(counters_)); });
  }

  ReasoningCounters counters() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return counters_;
  }

 private:
  // ---- listener threads
  void onGraph(dds::GraphWireSample& sample) {
    // The graph is taken (kept as latest_ and by jobs): the wire type reads a later sample into
    // it again only once none of them holds it.
    const std::shared_ptr<dds::GraphMessage> graph = std::move(sample.graph());
    if (!graph) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counters_.graphs_received;
        ++counters_.graphs_rejected;
      }
      log_.warn("graph_rejected", {{"reason", sample.error()}, {"scene_seq", sample.sceneSeq()}});
      return;
    }
    const std::uint64_t seq = graph->header.scene_seq;
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.graphs_received;
    if (silent_) {
      silent_ = false;
      log_.info("graph_resumed", {{"scene_seq", seq}});
    }
    if (seq == 0 || (latest_ && seq <= latest_->header.scene_seq)) {
      ++counters_.graphs_stale;
      log_.warn("graph_stale",
                {{"scene_seq", seq},
                 {"latest_seq", latest_ ? latest_->header.scene_seq : std::uint64_t{0}}});
      return;
    }
    latest_ = graph;
    log_.info("graph_received", {{"scene_seq", seq},
                                 {"source", graph->header.source},
                                 {"objects", graph->graph.objects.size()},
                                 {"edges", graph->graph.edges.size()}});
    // Requests for scenes that can no longer arrive are stale.
    for (auto it = pending_.begin(); it != pending_.end() && it->first < seq;) {
      for (const dds::TaskRequest& r : it->second) {
        ++counters_.requests_stale;
        log_.warn("request_stale",
                  {{"request_id", r.request_id}, {"scene_seq", it->first}, {"latest_seq", seq}});
      }
      it = pending_.erase(it);
    }
    // Planning work for the new graph replaces queued work for older graphs.
    jobs_.clear();
    if (standing_) jobs_.push_back({graph, *standing_});
    if (auto it = pending_.find(seq); it != pending_.end()) {
      for (const dds::TaskRequest& r : it->second) jobs_.push_back({graph, r});
      pending_.erase(it);
    }
    cv_.notify_all();
  }

  // Listener thread: a request that cannot be used (a payload the type refused, or one that
  // fails validation), counted and logged with the reason and what is known of it.
  void rejectRequest(const std::string& reason, nlohmann::json fields) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++counters_.requests_received;
      ++counters_.requests_rejected;
    }
    fields["reason"] = reason;
    log_.warn("request_rejected", fields);
  }

  void onRequest(const cairn_msgs::msg::TaskRequest& msg) {
    dds::TaskRequest request;
    try {
      request = dds::fromMsg(msg, options_.dds.limits);
    } catch (const InputError& e) {
      rejectRequest(e.what(), {{"request_id", msg.request_id()}});
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.requests_received;
    const std::uint64_t seq = request.header.scene_seq;
    const std::uint64_t latest = latest_ ? latest_->header.scene_seq : 0;
    log_.info("request_received", {{"request_id", request.request_id},
                                   {"task", taskJson(request.task)},
                                   {"scene_seq", seq}});
    if (seq == 0) {
      standing_ = request;
      if (latest_) jobs_.push_back({latest_, request});
    } else if (seq == latest) {
      jobs_.push_back({latest_, request});
    } else if (seq > latest) {
      pending_[seq].push_back(request);
      return;
    } else {
      ++counters_.requests_stale;
      log_.warn("request_stale",
                {{"request_id", request.request_id}, {"scene_seq", seq}, {"latest_seq", latest}});
      return;
    }
    cv_.notify_all();
  }

  void onLiveliness(int alive, int not_alive) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (upstream_.update(alive, not_alive)) ++counters_.upstream_lost;
  }

  void onDeadlineMissed(int total) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.deadline_missed;
    if (!silent_ && latest_) {
      silent_ = true;
      log_.warn("graph_deadline_missed", {{"topic", options_.dds.topic(dds::kGraphTopic)},
                                          {"total", total},
                                          {"latest_seq", latest_->header.scene_seq}});
    }
  }

  // ---- worker thread
  void run() {
    detail::StatsTimer stats(options_.stats_period_s);
    while (true) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait_until(lock, std::min(stats.next(), Clock::now() + std::chrono::seconds(1)),
                       [&] { return worker_.stopping() || !jobs_.empty(); });
        if (worker_.stopping()) break;
        if (stats.due(Clock::now())) log_.info("stats", countersJson(counters_));
        if (jobs_.empty()) continue;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      plan(job);
    }
  }

  reasoning::RemovalPlan makePlan(const reasoning::SupportGraph& graph,
                                  const reasoning::RemovalTask& task) const {
    if (graph.objects.empty()) {
      // Nothing on the table: clearing it is done; there is nothing to retrieve.
      throwInputErrorUnless(
          task.kind == reasoning::RemovalTask::Kind::kClear,
          "retrieve " + std::to_string(task.target) + ": the scene has no objects");
      reasoning::RemovalPlan plan;
      plan.task = task;
      plan.complete = true;
      plan.epsilon = options_.planner.epsilon;
      plan.hands = options_.planner.hands;
      plan.samples = graph.samples;
      plan.seed = graph.seed;
      plan.model = options_.model;
      return plan;
    }
    if (options_.model == "equilibrium") {
      const reasoning::EquilibriumModel model = reasoning::equilibriumModelOf(graph);
      reasoning::RemovalPlan plan = reasoning::planRemoval(model, task, options_.planner);
      plan.seed = graph.seed;
      return plan;
    }
    return reasoning::planRemoval(graph, task, options_.planner);
  }

  void plan(const Job& job) {
    const std::uint64_t seq = job.graph->header.scene_seq;
    const auto t0 = Clock::now();
    reasoning::RemovalPlan plan;
    try {
      plan = makePlan(job.graph->graph, job.request.task);
    } catch (const InputError& e) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counters_.plans_failed;
      }
      log_.warn("plan_failed", {{"reason", e.what()},
                                {"scene_seq", seq},
                                {"request_id", job.request.request_id}});
      return;
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!latest_ || latest_->header.scene_seq != seq) {
        ++counters_.plans_superseded;
        log_.info("plan_superseded",
                  {{"scene_seq", seq}, {"latest_seq", latest_ ? latest_->header.scene_seq : 0}});
        return;
      }
    }
    // Written without the lock: on a participant shared with other components, write() runs
    // their readers' callbacks on this thread (intra-process delivery). Only this thread
    // writes plans, so a newer scene's plan still follows this one.
    dds::MessageHeader header =
        job.graph->header;  // stamp, frame, sequence and source of the scene
    if (!plan_writer_->write(dds::toMsg(plan, header, job.request.request_id))) {
      log_.error("plan_write_failed", {{"scene_seq", seq}});
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++counters_.plans_published;
      counters_.last_sequence = seq;
    }
    if (plan_markers_) {
      plan_markers_->publish(
          [&] { return dds::planMarkers(plan, job.graph->graph, header, options_.markers); }, seq);
    }
    nlohmann::json order = nlohmann::json::array();
    for (const reasoning::RemovalStep& s : plan.steps) order.push_back(s.remove);
    log_.info("plan_published", {{"scene_seq", seq},
                                 {"request_id", job.request.request_id},
                                 {"task", taskJson(plan.task)},
                                 {"steps", plan.steps.size()},
                                 {"order", order},
                                 {"complete", plan.complete},
                                 {"max_risk", plan.maxRisk()},
                                 {"plan_s", seconds}});
  }

  ReasoningComponentOptions options_;
  const Logger& log_;
  std::unique_ptr<dds::Participant> own_participant_;  // null on a shared participant
  dds::Participant* participant_ = nullptr;
  std::unique_ptr<dds::Writer<cairn_msgs::msg::RemovalPlanPubSubType>> plan_writer_;
  std::unique_ptr<detail::MarkerWriter> plan_markers_;  // null: markers disabled
  std::unique_ptr<dds::Reader<dds::SupportGraphWireType>> graph_reader_;
  std::unique_ptr<dds::Reader<cairn_msgs::msg::TaskRequestPubSubType>> request_reader_;

  detail::ComponentWorker worker_;
  std::mutex& mutex_ = worker_.mutex();         // the component's state
  std::condition_variable& cv_ = worker_.cv();  // wakes the worker
  std::shared_ptr<const dds::GraphMessage> latest_;
  std::optional<dds::TaskRequest> standing_;
  std::map<std::uint64_t, std::vector<dds::TaskRequest>> pending_;
  std::deque<Job> jobs_;
  ReasoningCounters counters_;
  detail::UpstreamLiveliness upstream_{log_, options_.dds.topic(dds::kGraphTopic)};
  bool silent_ = false;
};

ReasoningComponent::ReasoningComponent(ReasoningComponentOptions options, const Logger& logger)
    : impl_(std::make_unique<Impl>(std::move(options), logger, nullptr)) {}
ReasoningComponent::ReasoningComponent(ReasoningComponentOptions options, const Logger& logger,
                                       dds::Participant& participant)
    : impl_(std::make_unique<Impl>(std::move(options), logger, &participant)) {}
ReasoningComponent::~ReasoningComponent() = default;
void ReasoningComponent::start() { impl_->start(); }
void ReasoningComponent::stop() { impl_->stop(); }
ReasoningCounters ReasoningComponent::counters() const { return impl_->counters(); }

}  // namespace cairn::components
