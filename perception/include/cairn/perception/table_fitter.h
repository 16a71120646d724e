#pragma once
/// @file
/// Fitting the supporting table: a RANSAC plane refined by least squares, oriented towards the
/// objects, with the convex hull of its inliers as its extent.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "cairn/core/table.h"

namespace cairn::perception {

/// Options of fitTable. The defaults suit a Kinect-class camera 0.5-1.5 m from the table
/// (depth noise of a few millimetres, slightly warped table tops).
struct TableFitOptions {
  double distance_threshold = 0.01;  ///< RANSAC inlier distance to the plane, m (> 0)
  int max_iterations = 1000;         ///< RANSAC iterations (>= 1)
  std::uint64_t seed = 0;            ///< seeds the sampling (fixed seed: deterministic result)
  int min_inliers = 50;              ///< fewer inliers (or input points) than this: no table (>= 3)

  /// True when usable; otherwise false with the reason in `*why` (if not null).
  bool isValid(std::string* why) const;
};

/// A fitted table with the inliers it was fitted from.
struct TableFit {
  Table table;               ///< plane, upward normal, hull of the inliers (frame of the points)
  std::vector<int> inliers;  ///< indices into the fitted points within distance_threshold
};

/// Fits the table plane to `points_C` (m, any frame; normally the camera frame C) with RANSAC
/// (PCL SACMODEL_PLANE) refined by least squares on the inliers. The normal is oriented towards
/// the side holding most of `object_points_C` (points within the distance threshold of the plane
/// do not vote); with no voting object points, towards the frame origin (the camera). The hull is
/// the 2-D convex hull of the inliers projected onto the plane, counter-clockwise around the
/// normal. Non-finite points are ignored (their indices never appear in `inliers`).
/// @throws InputError "no table: ..." when there are fewer than `min_inliers` finite points or
///         the best plane has fewer than `min_inliers` inliers; InputError for invalid options.
TableFit fitTablePlane(const std::vector<Eigen::Vector3f>& points_C,
                       const std::vector<Eigen::Vector3f>& object_points_C,
                       const TableFitOptions& options);

/// fitTablePlane's table only.
/// @throws as fitTablePlane.
Table fitTable(const std::vector<Eigen::Vector3f>& points_C,
               const std::vector<Eigen::Vector3f>& object_points_C, const TableFitOptions& options);

/// The convex hull of `points` projected onto `table`'s plane, counter-clockwise around its
/// normal (collinear points dropped). Fewer than 3 distinct projections give those projections.
std::vector<Eigen::Vector3d> projectedConvexHull(const Table& table,
                                                 const std::vector<Eigen::Vector3f>& points);

}  // namespace cairn::perception
