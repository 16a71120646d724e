#include "cairn/dds/message_limits.h"

namespace cairn::dds {

bool MessageLimits::isValid(std::string* why) const {
  auto fail = [why](const char* what) {
    if (why) *why = std::string("message limits: ") + what + " must be positive";
    return false;
  };
  if (max_points == 0) return fail("max_points");
  if (max_cloud_bytes == 0) return fail("max_cloud_bytes");
  if (max_point_fields == 0) return fail("max_point_fields");
  if (max_objects == 0) return fail("max_objects");
  if (max_edges == 0) return fail("max_edges");
  if (max_hull_points == 0) return fail("max_hull_points");
  if (max_steps == 0) return fail("max_steps");
  if (max_braces == 0) return fail("max_braces");
  if (max_samples == 0) return fail("max_samples");
  if (max_string == 0) return fail("max_string");
  auto above = [why](const char* what, std::uint64_t value, std::uint64_t limit,
                     const char* name) {
    if (why) {
      *why = std::string("message limits: ") + what + " " + std::to_string(value) +
             " exceeds the limit of " + std::to_string(limit) + " (cairn::limits::" + name + ")";
    }
    return false;
  };
  if (max_points > limits::kMaxCloudPoints)
    return above("max_points", max_points, limits::kMaxCloudPoints, "kMaxCloudPoints");
  if (max_objects > limits::kMaxObjects)
    return above("max_objects", max_objects, limits::kMaxObjects, "kMaxObjects");
  if (max_edges > limits::kMaxEdges)
    return above("max_edges", max_edges, limits::kMaxEdges, "kMaxEdges");
  if (max_steps > limits::kMaxSteps)
    return above("max_steps", max_steps, limits::kMaxSteps, "kMaxSteps");
  if (max_samples > limits::kMaxSamples)
    return above("max_samples", max_samples, limits::kMaxSamples, "kMaxSamples");
  return true;
}

}  // namespace cairn::dds
