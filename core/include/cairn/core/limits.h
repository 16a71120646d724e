#pragma once
/// @file
/// The hard limits on what a user or a peer can ask cairn to read, allocate or compute, in one
/// place. Every reader and every options struct checks sizes, counts and ids against these
/// *before* allocating, and rejects a larger value with an InputError that names the input (file,
/// field or option), the value and the limit (requireAtMost). The limits are far above any real
/// table-top scene (mOSD: <= 30 objects, <= 307 200 points, m <= 1000); they bound what one
/// small input can make cairn allocate (a 1e6 m waypoint, a forged length, -m 2^31).

#include <cstdint>
#include <string>

namespace cairn::limits {

/// Points of one cloud (a PCD file's WIDTH x HEIGHT, a DDS PointCloud2's width x height): 50
/// million, about 1 GB of output.
inline constexpr std::uint64_t kMaxCloudPoints = 50'000'000;
/// Objects of one scene (a cloud's labels, a scene / graph / plan / schedule's objects).
inline constexpr std::uint64_t kMaxObjects = 10'000;
/// Object ids are positive ints: 1 is the table, objects are 2 .. kMaxObjectId.
inline constexpr std::int64_t kMaxObjectId = 2'147'483'647;
/// Sampled scenes of a support graph or of a plan check (-m, "samples").
inline constexpr std::uint64_t kMaxSamples = 100'000;
/// Support edges of one graph (every ordered pair of 10 000 objects would be 10^8; a real graph
/// has tens).
inline constexpr std::uint64_t kMaxEdges = 1'000'000;
/// Steps of a removal plan and actions of a grasp schedule.
inline constexpr std::uint64_t kMaxSteps = 100'000;
/// Waypoints of one grasp action's path (JSON and DDS schedules).
inline constexpr std::uint64_t kMaxPathWaypoints = 100'000;
/// Poses checked densely along one path (check-plan): a 2 m path at 0.1 mm steps is 20 000.
inline constexpr std::uint64_t kMaxDensePoses = 200'000;
/// Bytes of a JSON file read whole (scene, graph, plan, schedule, config).
inline constexpr std::uint64_t kMaxJsonFileBytes = 1ull << 30;
/// Bytes of a recording file (read whole).
inline constexpr std::uint64_t kMaxRecordingFileBytes = 4ull << 30;
/// Bytes of a topic or type name (DDS, recordings).
inline constexpr std::uint64_t kMaxNameBytes = 4096;

/// @throws InputError "`what`: `value` exceeds the limit of `limit` (`name`)" when value > limit.
void requireAtMost(std::uint64_t value, std::uint64_t limit, const char* name,
                   const std::string& what);

}  // namespace cairn::limits
