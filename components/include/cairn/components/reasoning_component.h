#pragma once
/// @file
/// cairn-reasoning as a component: support graphs and task requests in, removal plans out
/// (cairn_msgs/RemovalPlan on rt/<prefix>/removal_plan, RELIABLE + TRANSIENT_LOCAL + KEEP_LAST 1).
///
/// Consistency rules:
/// - A graph whose scene sequence number is not above the last accepted one is stale: dropped
///   and counted. A graph that fails validation is rejected, logged and counted.
/// - The standing request (the default task of the options, replaced by each valid request with
///   header.scene_seq 0) is planned on every new graph. A request for one scene
///   (header.scene_seq = N) is planned on graph N: now if N is the latest graph, when it arrives
///   if N is newer, never if N is older (stale: dropped and counted).
/// - A plan carries the sequence number of the graph it was made from, and is only published if
///   no newer graph arrived while it was made (otherwise it is superseded, counted, and the newer
///   graph is planned instead): nothing stale is published.
/// - The graph writer's liveliness (2 s lease) and deadline are watched: a dead or silent
///   perception is logged (upstream_lost / graph_deadline_missed) and counted; the component
///   keeps running and plans the next graph that arrives.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "cairn/components/log.h"
#include "cairn/dds/dds_settings.h"
#include "cairn/dds/marker_options.h"
#include "cairn/reasoning/removal_planner.h"

namespace cairn::dds {
class Participant;  // cairn/dds/participant.h
}  // namespace cairn::dds

namespace cairn::components {

/// Everything the reasoning component needs.
struct ReasoningComponentOptions {
  dds::DdsSettings dds;
  /// The standing task before any request arrives; nullopt: wait for a request.
  std::optional<reasoning::RemovalTask> default_task = reasoning::RemovalTask::clear();
  reasoning::RemovalPlannerOptions planner;
  /// Stability model of the planner: "support-edges" (the graph's per-sample edges) or
  /// "equilibrium" (static equilibrium on the regenerated sampled scenes; slower, exact for
  /// redundant supports).
  std::string model = "support-edges";
  /// Counters are logged every this many seconds (0: only at shutdown).
  double stats_period_s = 30.0;
  /// visualization_msgs/MarkerArray of each plan on rt/<prefix>/markers/plan
  /// (marker_conversion.h); markers.enabled false: none.
  dds::MarkerOptions markers;

  /// True when usable; otherwise false with the reason in `*why` (if not null).
  bool isValid(std::string* why) const;
};

/// What the component did so far.
struct ReasoningCounters {
  std::uint64_t graphs_received = 0;
  std::uint64_t graphs_rejected = 0;  ///< failed validation
  std::uint64_t graphs_stale = 0;     ///< sequence number not above the last accepted
  std::uint64_t requests_received = 0;
  std::uint64_t requests_rejected = 0;
  std::uint64_t requests_stale = 0;  ///< for a scene older than the latest graph
  std::uint64_t plans_published = 0;
  std::uint64_t plans_failed = 0;      ///< the planner refused (e.g. unknown target)
  std::uint64_t plans_superseded = 0;  ///< a newer graph arrived while planning
  std::uint64_t upstream_lost = 0;     ///< the graph writer's liveliness was lost
  std::uint64_t deadline_missed = 0;   ///< no graph within the deadline
  std::uint64_t last_sequence = 0;     ///< sequence of the last published plan
};

/// The running component (see the file comment). Thread-safe.
class ReasoningComponent {
 public:
  /// @throws InputError for invalid options; DdsError when DDS refuses.
  ReasoningComponent(ReasoningComponentOptions options, const Logger& logger);
  /// The same on `participant` (not owned; it must outlive the component) instead of a
  /// participant of its own: the components of one process share one (cairn bringup), which
  /// spares them discovering one another and, with DDS Security, their handshakes. It must
  /// have been made from the participant part of options.dds (domain, QoS profiles,
  /// participant profile, initial peers, security).
  /// @throws InputError for invalid options or a participant made with other settings;
  ///         DdsError when DDS refuses.
  ReasoningComponent(ReasoningComponentOptions options, const Logger& logger,
                     dds::Participant& participant);
  ~ReasoningComponent();
  ReasoningComponent(const ReasoningComponent&) = delete;
  ReasoningComponent& operator=(const ReasoningComponent&) = delete;

  /// Starts the worker. Idempotent.
  void start();
  /// Stops the worker and logs the counters. Idempotent.
  void stop();
  ReasoningCounters counters() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn::components
