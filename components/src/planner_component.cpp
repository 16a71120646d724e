#include "cairn/components/planner_component.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "cairn/core/error.h"
#include "cairn/dds/graph_conversion.h"
#include "cairn/dds/graph_wire.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/plan_conversion.h"
#include "cairn/dds/schedule_conversion.h"
#include "cairn/components/socket_buffers.h"
#include "cairn_msgs/msg/GraspSchedulePubSubTypes.h"
#include "cairn_msgs/msg/RemovalPlanPubSubTypes.h"
#include "component_participant.h"
#include "component_worker.h"
#include "endpoint_logging.h"
#include "stats_period.h"
#include "upstream_liveliness.h"

namespace cairn::components {

using Clock = std::chrono::steady_clock;

// Plans kept while waiting for their graph (see onPlan).
constexpr std::size_t kMaxPendingPlans = 16;

bool PlannerComponentOptions::isValid(std::string* why) const {
  if (!dds.isValid(why)) return false;
  std::string w;
  if (!scheduler.isValid(&w)) {
    if (why) *why = "planner: " + w;
    return false;
  }
  if (!inflation.isValid(&w)) {
    if (why) *why = "planner.inflation: " + w;
    return false;
  }
  if (!(stats_period_s >= 0.0)) {
    if (why) *why = "planner.stats_period_s must be >= 0";
    return false;
  }
  return true;
}

namespace {

nlohmann::json countersJson(const PlannerCounters& c) {
  return {{"graphs_received", c.graphs_received},
          {"graphs_rejected", c.graphs_rejected},
          {"graphs_stale", c.graphs_stale},
          {"plans_received", c.plans_received},
          {"plans_rejected", c.plans_rejected},
          {"plans_other_scene", c.plans_other_scene},
          {"schedules_published", c.schedules_published},
          {"schedules_incomplete", c.schedules_incomplete},
          {"schedules_superseded", c.schedules_superseded},
          {"upstream_lost", c.upstream_lost},
          {"last_sequence", c.last_sequence}};
}

std::string idList(const std::vector<int>& ids) {
  if (ids.empty()) return "none";
  std::ostringstream s;
  for (std::size_t i = 0; i < ids.size(); ++i) s << (i ? "," : "") << ids[i];
  return s.str();
}

// A graph the planner can plan in: the message and its planning scene.
struct SceneEntry {
  dds::MessageHeader header;
  planner::PlanningScene scene;
};

// Why `plan` cannot be scheduled in `scene` before planning starts; empty when it can.
std::string planProblem(const reasoning::RemovalPlan& plan, const planner::PlanningScene& scene,
                        std::uint64_t seq) {
  const std::vector<int> ids = scene.objectIds();
  auto known = [&](int id) { return std::binary_search(ids.begin(), ids.end(), id); };
  const std::string of_scene = " (scene " + std::to_string(seq) + " has objects " + idList(ids) + ")";
  for (const reasoning::RemovalStep& s : plan.steps) {
    for (int id : s.brace) {
      if (!known(id)) return "unknown object " + std::to_string(id) + ": a step braces it" + of_scene;
    }
    if (!known(s.remove)) {
      return "unknown object " + std::to_string(s.remove) + ": a step removes it" + of_scene;
    }
  }
  std::vector<int> objects = plan.objects;
  std::sort(objects.begin(), objects.end());
  if (objects != ids) {
    return "the plan was made for objects " + idList(objects) + ", not for this scene's" +
           of_scene;
  }
  if (plan.steps.empty() && !ids.empty()) return "empty plan: no removal steps" + of_scene;
  return {};
}

// One schedule to make: this plan in this scene.
struct Job {
  std::shared_ptr<const SceneEntry> scene;
  dds::PlanMessage plan;
};

}  // namespace

class PlannerComponent::Impl {
 public:
  Impl(PlannerComponentOptions options, const Logger& logger, dds::Participant* shared)
      : options_(std::move(options)), log_(logger) {
    std::string why;
    if (!options_.isValid(&why)) throw InputError(why);
    participant_ = &detail::componentParticipant(options_.dds, "cairn-planner", shared,
                                                 &own_participant_);
    dds::EndpointEvents schedule_events =
        detail::loggedEndpointEvents(log_, "schedule", "schedule_subscribers");
    schedule_writer_ = std::make_unique<dds::Writer<cairn_msgs::msg::GraspSchedulePubSubType>>(
        *participant_, options_.dds.topic(dds::kScheduleTopic), dds::kResultWriterProfile,
        schedule_events);

    dds::EndpointEvents graph_events =
        detail::loggedEndpointEvents(log_, "graph", "graph_publishers");
    graph_events.liveliness = [this](int alive, int not_alive) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (graph_upstream_.update(alive, not_alive)) ++counters_.upstream_lost;
    };
    // The wire type reads each graph straight from its payload, with fromMsg's checks.
    graph_reader_ = std::make_unique<dds::Reader<dds::SupportGraphWireType>>(
        *participant_, options_.dds.topic(dds::kGraphTopic), dds::kResultReaderProfile,
        [this](dds::GraphWireSample&& sample, const dds::SampleMeta&) { onGraph(sample); },
        graph_events, std::make_unique<dds::SupportGraphWireType>(options_.dds.limits));
    dds::EndpointEvents plan_events = detail::loggedEndpointEvents(log_, "plan", "plan_publishers");
    plan_events.liveliness = [this](int alive, int not_alive) { onLiveliness(alive, not_alive); };
    plan_events.payload_refused = [this](const std::string& reason) {
      rejectPlan(reason, nlohmann::json::object());
    };
    plan_reader_ = std::make_unique<dds::Reader<cairn_msgs::msg::RemovalPlanPubSubType>>(
        *participant_, options_.dds.topic(dds::kPlanTopic), dds::kResultReaderProfile,
        [this](cairn_msgs::msg::RemovalPlan&& msg, const dds::SampleMeta&) { onPlan(msg); },
        plan_events);
    if (own_participant_) logSocketBufferCaps(log_, *participant_);
    log_.info("started", {{"domain_id", options_.dds.domain_id},
                          {"graph_topic", options_.dds.topic(dds::kGraphTopic)},
                          {"plan_topic", options_.dds.topic(dds::kPlanTopic)},
                          {"schedule_topic", options_.dds.topic(dds::kScheduleTopic)},
                          {"motion_planner", options_.scheduler.motion.planner},
                          {"seed", options_.scheduler.seed},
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
          plan_reader_.reset();
        },
        [this] { log_.info("stopped", countersJson(counters_)); });
  }

  PlannerCounters counters() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return counters_;
  }

 private:
  // ---- listener threads
  void onGraph(dds::GraphWireSample& sample) {
    auto entry = std::make_shared<SceneEntry>();
    try {
      // Not kept: the sample reads a later graph into the same storage.
      const dds::GraphMessage* graph = sample.graph().get();
      if (!graph) throw InputError(sample.error());
      entry->header = graph->header;
      entry->scene = planner::planningSceneFrom(graph->graph.scene, options_.inflation);
    } catch (const InputError& e) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counters_.graphs_received;
        ++counters_.graphs_rejected;
      }
      log_.warn("graph_rejected", {{"reason", e.what()}, {"scene_seq", sample.sceneSeq()}});
      return;
    }
    const std::uint64_t seq = entry->header.scene_seq;
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.graphs_received;
    if (seq == 0 || (latest_ && seq <= latest_->header.scene_seq)) {
      ++counters_.graphs_stale;
      log_.warn("graph_stale",
                {{"scene_seq", seq},
                 {"latest_seq", latest_ ? latest_->header.scene_seq : std::uint64_t{0}}});
      return;
    }
    latest_ = entry;
    log_.info("graph_received", {{"scene_seq", seq},
                                 {"source", entry->header.source},
                                 {"objects", entry->scene.objects.size()},
                                 {"unmodelled", entry->scene.unmodelled}});
    // Plans waiting for an older graph can no longer be scheduled: their scene is gone.
    for (auto it = pending_.begin(); it != pending_.end() && it->first < seq;) {
      for (const dds::PlanMessage& p : it->second) dropOtherScene(p, seq);
      it = pending_.erase(it);
    }
    // Queued work for older scenes is superseded by the new scene.
    for (const Job& j : jobs_) {
      ++counters_.schedules_superseded;
      log_.info("schedule_superseded", {{"scene_seq", j.plan.header.scene_seq},
                                        {"latest_seq", seq},
                                        {"request_id", j.plan.request_id}});
    }
    jobs_.clear();
    if (auto it = pending_.find(seq); it != pending_.end()) {
      for (dds::PlanMessage& p : it->second) enqueue(latest_, std::move(p));
      pending_.erase(it);
    }
    cv_.notify_all();
  }

  // Listener thread: a plan message that cannot be used (a payload the type refused, or one
  // that fails validation), counted and logged with the reason and what is known of it.
  void rejectPlan(const std::string& reason, nlohmann::json fields) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++counters_.plans_received;
      ++counters_.plans_rejected;
    }
    fields["reason"] = reason;
    log_.warn("plan_rejected", fields);
  }

  void onPlan(const cairn_msgs::msg::RemovalPlan& msg) {
    dds::PlanMessage plan;
    try {
      plan = dds::fromMsg(msg, options_.dds.limits);
    } catch (const InputError& e) {
      rejectPlan(e.what(),
                 {{"scene_seq", msg.header().scene_seq()}, {"request_id", msg.request_id()}});
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.plans_received;
    const std::uint64_t seq = plan.header.scene_seq;
    const std::uint64_t latest = latest_ ? latest_->header.scene_seq : 0;
    log_.info("plan_received", {{"scene_seq", seq},
                                {"request_id", plan.request_id},
                                {"steps", plan.plan.steps.size()}});
    if (seq != 0 && seq == latest) {
      enqueue(latest_, std::move(plan));
      cv_.notify_all();
    } else if (seq > latest) {
      pending_[seq].push_back(std::move(plan));  // its graph has not arrived yet
      // Bounded: a stream of plans whose graphs never come (a publisher of another scene
      // numbering) must not grow without end; the oldest go first.
      std::size_t waiting = 0;
      for (const auto& entry : pending_) waiting += entry.second.size();
      while (waiting > kMaxPendingPlans) {
        auto oldest = pending_.begin();
        dropOtherScene(oldest->second.front(), latest);
        oldest->second.erase(oldest->second.begin());
        if (oldest->second.empty()) pending_.erase(oldest);
        --waiting;
      }
    } else {
      dropOtherScene(plan, latest);
    }
  }

  // With mutex_ held. A plan that passes the checks against its scene is queued.
  void enqueue(const std::shared_ptr<const SceneEntry>& scene, dds::PlanMessage plan) {
    const std::string problem = planProblem(plan.plan, scene->scene, scene->header.scene_seq);
    if (!problem.empty()) {
      ++counters_.plans_rejected;
      log_.warn("plan_rejected", {{"reason", problem},
                                  {"scene_seq", plan.header.scene_seq},
                                  {"request_id", plan.request_id}});
      return;
    }
    jobs_.push_back({scene, std::move(plan)});
  }

  // With mutex_ held.
  void dropOtherScene(const dds::PlanMessage& plan, std::uint64_t latest) {
    ++counters_.plans_other_scene;
    log_.warn("plan_other_scene",
              {{"reason", "the plan is of scene " + std::to_string(plan.header.scene_seq) +
                              ", the latest support graph is of scene " + std::to_string(latest)},
               {"scene_seq", plan.header.scene_seq},
               {"latest_seq", latest},
               {"request_id", plan.request_id}});
  }

  void onLiveliness(int alive, int not_alive) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (upstream_.update(alive, not_alive)) ++counters_.upstream_lost;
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
      schedule(job);
    }
  }

  void schedule(const Job& job) {
    const std::uint64_t seq = job.scene->header.scene_seq;
    planner::GraspSchedule schedule;
    planner::GraspSchedulerStats stats;
    if (job.plan.plan.steps.empty()) {
      // Nothing on the table (planProblem refuses an empty plan otherwise): nothing to do.
      schedule.source = job.scene->scene.source;
      schedule.seed = options_.scheduler.seed;
      schedule.planner = options_.scheduler.motion.planner;
      schedule.task = job.plan.plan.task;
      schedule.complete = true;
    } else {
      try {
        schedule = planner::scheduleGrasps(job.scene->scene, job.plan.plan, options_.scheduler,
                                           &stats);
      } catch (const InputError& e) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counters_.plans_rejected;
        log_.warn("plan_rejected", {{"reason", e.what()},
                                    {"scene_seq", seq},
                                    {"request_id", job.plan.request_id}});
        return;
      }
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!latest_ || latest_->header.scene_seq != seq) {
        ++counters_.schedules_superseded;
        log_.info("schedule_superseded",
                  {{"scene_seq", seq}, {"latest_seq", latest_ ? latest_->header.scene_seq : 0}});
        return;
      }
    }
    // Written without the lock: on a participant shared with other components, write() runs
    // their readers' callbacks on this thread (intra-process delivery). Only this thread
    // writes schedules, so a newer scene's schedule still follows this one.
    // The plan's header is its graph's: stamp, frame, sequence and source of the scene.
    if (!schedule_writer_->write(dds::toMsg(schedule, job.plan.header, job.plan.request_id))) {
      log_.error("schedule_write_failed", {{"scene_seq", seq}});
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++counters_.schedules_published;
      if (!schedule.complete) ++counters_.schedules_incomplete;
      counters_.last_sequence = seq;
    }
    nlohmann::json fields = {{"scene_seq", seq},
                             {"request_id", job.plan.request_id},
                             {"actions", schedule.actions.size()},
                             {"steps_planned", schedule.steps_planned},
                             {"steps_total", schedule.steps_total},
                             {"complete", schedule.complete},
                             {"ompl_queries", stats.ompl_queries},
                             {"planning_s", schedule.planning_time}};
    if (const planner::GraspAction* f = schedule.firstFailure()) {
      fields["failure"] = {{"step", f->step},
                           {"object", f->object_id},
                           {"action", planner::toString(f->kind)},
                           {"kind", planner::toString(f->failure)},
                           {"reason", f->reason}};
    }
    if (schedule.complete) {
      log_.info("schedule_published", fields);
    } else {
      log_.warn("schedule_published", fields);
    }
  }

  PlannerComponentOptions options_;
  const Logger& log_;
  std::unique_ptr<dds::Participant> own_participant_;  // null on a shared participant
  dds::Participant* participant_ = nullptr;
  std::unique_ptr<dds::Writer<cairn_msgs::msg::GraspSchedulePubSubType>> schedule_writer_;
  std::unique_ptr<dds::Reader<dds::SupportGraphWireType>> graph_reader_;
  std::unique_ptr<dds::Reader<cairn_msgs::msg::RemovalPlanPubSubType>> plan_reader_;

  detail::ComponentWorker worker_;
  std::mutex& mutex_ = worker_.mutex();         // the component's state
  std::condition_variable& cv_ = worker_.cv();  // wakes the worker
  std::shared_ptr<const SceneEntry> latest_;
  std::map<std::uint64_t, std::vector<dds::PlanMessage>> pending_;  // plans of graphs not yet here
  std::deque<Job> jobs_;
  PlannerCounters counters_;
  detail::UpstreamLiveliness upstream_{log_, options_.dds.topic(dds::kPlanTopic)};
  detail::UpstreamLiveliness graph_upstream_{log_, options_.dds.topic(dds::kGraphTopic)};
};

PlannerComponent::PlannerComponent(PlannerComponentOptions options, const Logger& logger)
    : impl_(std::make_unique<Impl>(std::move(options), logger, nullptr)) {}
PlannerComponent::PlannerComponent(PlannerComponentOptions options, const Logger& logger,
                                   dds::Participant& participant)
    : impl_(std::make_unique<Impl>(std::move(options), logger, &participant)) {}
PlannerComponent::~PlannerComponent() = default;
void PlannerComponent::start() { impl_->start(); }
void PlannerComponent::stop() { impl_->stop(); }
PlannerCounters PlannerComponent::counters() const { return impl_->counters(); }

}  // namespace cairn::components
