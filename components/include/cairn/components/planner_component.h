#pragma once
/// @file
/// cairn-planner as a component: support graphs and removal plans in, grasp schedules out
/// (cairn_msgs/GraspSchedule on rt/<prefix>/grasp_schedule, profile cairn_result_writer:
/// RELIABLE + TRANSIENT_LOCAL + KEEP_LAST 1, so a late subscriber gets the latest schedule).
///
/// Pairing rules (a plan is made from the graph of the same scene sequence number, and carries
/// that graph's header):
/// - A graph whose sequence number is not above the last accepted one is stale: dropped and
///   counted. A graph that fails validation, or whose scene the planner cannot use, is rejected,
///   logged and counted.
/// - A plan of the latest graph is scheduled. A plan of a newer scene than the latest graph waits
///   for its graph (the two come over different readers, in either order); it is dropped as "of
///   another scene" when a still newer graph arrives first. A plan of an older scene is of
///   another scene: dropped, logged (plan_other_scene) and counted.
/// - A plan that fails validation, has no steps (for a scene that has objects), names an object
///   the graph does not have, or was made for other objects is rejected with the reason
///   (plan_rejected) and counted.
/// - A schedule is only published if no newer graph arrived before or while it was planned
///   (otherwise it is superseded and counted). Schedules with unplanned steps (unreachable, no collision-free
///   grasp, time budget) are published too (complete = false) and counted as incomplete.
/// - The plan and graph writers' liveliness is watched: a dead reasoning or perception is
///   logged (upstream_lost, naming the topic) and counted; the component keeps running.

#include <cstdint>
#include <memory>
#include <string>

#include "cairn/components/log.h"
#include "cairn/dds/dds_settings.h"
#include "cairn/planner/grasp_scheduler.h"
#include "cairn/planner/planning_scene.h"

namespace cairn::dds {
class Participant;  // cairn/dds/participant.h
}  // namespace cairn::dds

namespace cairn::components {

/// Everything the planner component needs.
struct PlannerComponentOptions {
  dds::DdsSettings dds;
  planner::GraspSchedulerOptions scheduler;  ///< robot, candidates, motion planner, seed
  planner::UncertaintyInflation inflation;   ///< how position uncertainty inflates obstacles
  /// Counters are logged every this many seconds (0: only at shutdown).
  double stats_period_s = 30.0;

  /// True when usable; otherwise false with the reason in `*why` (if not null).
  bool isValid(std::string* why) const;
};

/// What the component did so far.
struct PlannerCounters {
  std::uint64_t graphs_received = 0;
  std::uint64_t graphs_rejected = 0;  ///< failed validation or an unusable planning scene
  std::uint64_t graphs_stale = 0;     ///< sequence number not above the last accepted
  std::uint64_t plans_received = 0;
  std::uint64_t plans_rejected = 0;     ///< invalid, empty, unknown object, other objects
  std::uint64_t plans_other_scene = 0;  ///< of a scene that is not (or no longer) the latest
  std::uint64_t schedules_published = 0;
  std::uint64_t schedules_incomplete = 0;  ///< published with a step that could not be planned
  std::uint64_t schedules_superseded = 0;  ///< a newer graph arrived before it was published
  std::uint64_t upstream_lost = 0;         ///< a plan or graph writer's liveliness was lost
  std::uint64_t last_sequence = 0;         ///< sequence of the last published schedule
};

/// The running component (see the file comment). Thread-safe.
class PlannerComponent {
 public:
  /// @throws InputError for invalid options; DdsError when DDS refuses.
  PlannerComponent(PlannerComponentOptions options, const Logger& logger);
  /// The same on `participant` (not owned; it must outlive the component) instead of a
  /// participant of its own: the components of one process share one (cairn bringup), which
  /// spares them discovering one another and, with DDS Security, their handshakes. It must
  /// have been made from the participant part of options.dds (domain, QoS profiles,
  /// participant profile, initial peers, security).
  /// @throws InputError for invalid options or a participant made with other settings;
  ///         DdsError when DDS refuses.
  PlannerComponent(PlannerComponentOptions options, const Logger& logger,
                   dds::Participant& participant);
  ~PlannerComponent();
  PlannerComponent(const PlannerComponent&) = delete;
  PlannerComponent& operator=(const PlannerComponent&) = delete;

  /// Starts the worker. Idempotent.
  void start();
  /// Stops the worker and logs the counters. Idempotent.
  void stop();
  PlannerCounters counters() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn::components
