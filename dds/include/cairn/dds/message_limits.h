#pragma once
/// @file
/// Limits that incoming DDS samples must respect. A sample beyond a limit is rejected as
/// oversized (InputError naming the field and the limit); the component logs and counts it and
/// keeps running.

#include <cstdint>
#include <string>

#include "cairn/core/limits.h"

namespace cairn::dds {

/// Upper bounds on incoming samples. The quantities a file reader also bounds (points, objects,
/// edges, steps, samples) default to the one hard limit of cairn/core/limits.h and may only be
/// lowered (a config's dds.limits); the others are the DDS edge's own and fit Kinect-class
/// clouds (640 x 480) and table-top scenes with room to spare.
struct MessageLimits {
  std::uint64_t max_points = limits::kMaxCloudPoints;  ///< points of a cloud (width x height)
  std::uint64_t max_cloud_bytes = 128u << 20;  ///< bytes of a cloud's data, 128 MiB
  std::uint32_t max_point_fields = 32;      ///< fields of a cloud (x y z rgb label, ...)
  std::uint32_t max_objects = limits::kMaxObjects;  ///< objects of a graph, plan or schedule
  std::uint32_t max_edges = limits::kMaxEdges;      ///< edges of a support graph
  std::uint32_t max_hull_points = 4096;     ///< points of the table hull
  std::uint32_t max_steps = limits::kMaxSteps;      ///< steps of a removal plan
  std::uint32_t max_braces = 64;            ///< braced objects of one step
  std::uint32_t max_samples = limits::kMaxSamples;  ///< m, sampled scenes of a graph
  std::uint32_t max_string = 4096;          ///< characters of any string field

  /// True when every limit is positive and none exceeds its hard limit (limits.h); otherwise
  /// false with the reason in `*why` (if not null).
  bool isValid(std::string* why) const;
};

}  // namespace cairn::dds
