#pragma once
/// @file
/// cairn-perception as a component: clouds in (PCD files, or sensor_msgs/PointCloud2 on a
/// topic), the probabilistic support graph out (cairn_msgs/SupportGraph on
/// rt/<prefix>/support_graph, RELIABLE + TRANSIENT_LOCAL + KEEP_LAST 1).
///
/// Per accepted cloud: makeScene (labels -> table + objects), fitScene (the modified RANSAC),
/// estimateSupportGraph (m sampled scenes), publish. Each accepted cloud gets the next scene
/// sequence number; the numbers start at `first_sequence`, or (0) at the start time in
/// microseconds since the Unix epoch, so a restarted perception continues above every number it
/// published before. A cloud that arrives while another is processed waits in a one-cloud slot
/// (KEEP_LAST 1: a newer cloud replaces it, counted as superseded). Bad clouds and scenes that
/// cannot be processed are logged with the reason and counted; the component keeps running.

#include <cstdint>
#include <memory>
#include <string>

#include "cairn/components/log.h"
#include "cairn/dds/dds_settings.h"
#include "cairn/dds/marker_options.h"
#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/reasoning/support_graph.h"

namespace cairn::dds {
class Participant;  // cairn/dds/participant.h
}  // namespace cairn::dds

namespace cairn::components {

/// Where the clouds come from.
struct PerceptionInput {
  enum class Kind {
    kPcdFile,       ///< one PCD file: published once, or every 1/rate_hz s as a new scene
    kPcdDirectory,  ///< every *.pcd of a directory in name order, at rate_hz (optionally looped)
    kTopic,         ///< sensor_msgs/PointCloud2 samples on `topic`
  };
  Kind kind = Kind::kPcdFile;
  std::string path;      ///< file or directory (kPcdFile, kPcdDirectory)
  double rate_hz = 0.0;  ///< files per second (> 0 for a directory; 0 = once for a file)
  bool loop = false;     ///< directory: start over after the last file
  /// DDS topic of the clouds (kTopic); empty: rt/<prefix>/cloud. A ROS 2 topic /camera/points is
  /// the DDS topic "rt/camera/points".
  std::string topic;
  /// kTopic: report (once) when no cloud arrived for this long, s (> 0).
  double silence_timeout_s = 5.0;

  /// True when usable; otherwise false with the reason in `*why` (if not null).
  bool isValid(std::string* why) const;
};

/// Everything the perception component needs.
struct PerceptionComponentOptions {
  dds::DdsSettings dds;
  PerceptionInput input;
  perception::SceneLoadOptions scene;  ///< label scheme, table fit, gravity
  perception::FitterOptions fitter;    ///< the modified RANSAC
  /// m, seed, method. The default posterior is the library's (prob-rest, the standing
  /// scene): the wire format (cairn_msgs/SupportGraph) carries the reach Gaussians and the kept
  /// draws with their redraws, so a receiver regenerates every sample (SupportGraph::sampleScene).
  reasoning::SupportGraphOptions support;
  /// First scene sequence number; 0: the start time in microseconds since the Unix epoch.
  std::uint64_t first_sequence = 0;
  /// Counters are logged every this many seconds (0: only at shutdown).
  double stats_period_s = 30.0;
  /// visualization_msgs/MarkerArray of each graph on rt/<prefix>/markers/scene
  /// (marker_conversion.h); markers.enabled false: none.
  dds::MarkerOptions markers;

  /// True when usable; otherwise false with the reason in `*why` (if not null).
  bool isValid(std::string* why) const;
};

/// What the component did so far.
struct PerceptionCounters {
  std::uint64_t clouds_received = 0;    ///< samples on the cloud topic / PCD files read
  std::uint64_t clouds_rejected = 0;    ///< malformed samples / unreadable files
  std::uint64_t clouds_superseded = 0;  ///< replaced in the slot by a newer cloud before use
  std::uint64_t scenes_failed = 0;      ///< accepted clouds that could not be processed
  std::uint64_t graphs_published = 0;
  std::uint64_t input_silences = 0;  ///< times the cloud topic fell silent
  /// Clouds lost on the way (a gap in a writer's sequence numbers: never arrived, or arrived
  /// incomplete and was dropped); logged as `clouds_lost`.
  std::uint64_t clouds_lost = 0;
  /// Datagrams the kernel dropped on this process's UDP sockets since the start (a receive
  /// buffer overflow: fragments of clouds); logged as `datagrams_dropped`.
  std::uint64_t datagrams_dropped = 0;
  std::uint64_t last_sequence = 0;  ///< sequence number of the last published graph
};

/// The running component (see the file comment). Thread-safe.
class PerceptionComponent {
 public:
  /// Joins the domain (participant, graph writer, cloud reader for kTopic).
  /// @throws InputError for invalid options; DdsError when DDS refuses.
  PerceptionComponent(PerceptionComponentOptions options, const Logger& logger);
  /// The same on `participant` (not owned; it must outlive the component) instead of a
  /// participant of its own: the components of one process share one (cairn bringup), which
  /// spares them discovering one another and, with DDS Security, their handshakes. It must
  /// have been made from the participant part of options.dds (domain, QoS profiles,
  /// participant profile, initial peers, security).
  /// @throws InputError for invalid options or a participant made with other settings;
  ///         DdsError when DDS refuses.
  PerceptionComponent(PerceptionComponentOptions options, const Logger& logger,
                      dds::Participant& participant);
  ~PerceptionComponent();
  PerceptionComponent(const PerceptionComponent&) = delete;
  PerceptionComponent& operator=(const PerceptionComponent&) = delete;

  /// Starts the worker. Idempotent.
  void start();
  /// Stops the worker (an ongoing fit finishes first) and logs the counters. Idempotent.
  void stop();
  /// True when the input is exhausted (a file published once, a directory without loop done).
  bool inputDone() const;
  PerceptionCounters counters() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn::components
