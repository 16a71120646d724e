#pragma once
/// @file
/// A point cloud of a table-top scene, as read from a PCD file, rendered or received on DDS.
/// Points are plain Eigen vectors in the camera frame C (x right, y down, z forward), metres.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace cairn {

/// The raw cloud. `points`, `colors` and `labels` have the same length (colors may be empty).
/// Organized clouds keep width x height layout with NaN points; unorganized have height 1.
struct PointCloud {
  std::vector<Eigen::Vector3f> points;  ///< m, frame C; NaN marks missing data
  std::vector<std::uint32_t> colors;    ///< packed 0x00RRGGBB, or empty
  std::vector<std::uint32_t> labels;    ///< raw labels as stored, or empty
  std::uint32_t width = 0;
  std::uint32_t height = 1;
  bool isOrganized() const { return height > 1; }
};

}  // namespace cairn
