#pragma once
/// @file
/// Segmentation of an unlabelled table-top cloud into objects: the table plane by RANSAC, then
/// the points above the table split into segments, either by Locally Convex Connected Patches
/// (LCCP: supervoxels merged across convex edges, Stein et al. CVPR 2014) or by Euclidean
/// clustering (segments are connected components at a distance tolerance).

#include <cstdint>
#include <string>

#include "cairn/core/primitive.h"
#include "cairn/perception/point_cloud_scene.h"
#include "cairn/perception/table_fitter.h"

namespace cairn::perception {
using cairn::toString;  // core's overloads stay visible beside this library's

/// The segmentation algorithm.
enum class SegmentationMethod {
  kLccp,       ///< supervoxels + locally convex connected patches: splits touching objects
  kEuclidean,  ///< Euclidean clusters: fast, but touching objects become one segment
};
/// "lccp" or "euclidean".
const char* toString(SegmentationMethod method);
/// @throws InputError for a name other than "lccp" / "euclidean".
SegmentationMethod segmentationMethodFromString(const std::string& name);

/// Options of segmentScene. The defaults are for a Kinect-class camera 0.5-1.5 m from the table
/// (point spacing about 1-3 mm, depth noise 1-5 mm); lengths in metres, angles in degrees.
struct SegmentationOptions {
  SegmentationMethod method = SegmentationMethod::kLccp;
  TableFitOptions table;         ///< the table plane (fitted to all finite points)
  double min_height = 0.01;      ///< object points are higher above the table than this (> 0)
  double max_height = 0.6;       ///< ... and not higher than this (> min_height)
  double hull_margin = 0.0;      ///< ... and project inside the table hull grown by this (>= 0)
  int min_segment_points = 100;  ///< smaller segments are dropped as noise (>= 1)

  // LCCP (method kLccp).
  double voxel_resolution = 0.0075;       ///< supervoxel octree leaf size (> 0)
  double seed_resolution = 0.03;          ///< supervoxel seed spacing (> voxel_resolution)
  double color_importance = 0.0;          ///< supervoxel weight of colour distance (>= 0)
  double spatial_importance = 1.0;        ///< supervoxel weight of spatial distance (>= 0)
  double normal_importance = 4.0;         ///< supervoxel weight of normal difference (>= 0)
  double concavity_tolerance_deg = 10.0;  ///< concave edges flatter than this still merge, deg
  double smoothness_threshold = 0.1;      ///< LCCP smoothness check (0 disables it, else > 0)
  bool extended_convexity = false;  ///< LCCP k-factor 1: an edge must be convex to neighbours too
  bool sanity_criterion = true;     ///< LCCP sanity check of convex edges (singular connections)
  int min_supervoxels = 3;          ///< LCCP merges segments of fewer supervoxels (>= 0)

  // Euclidean clustering (method kEuclidean).
  double cluster_tolerance = 0.01;  ///< neighbour distance within one cluster (> 0)

  /// True when usable; otherwise false with the reason in `*why` (if not null).
  bool isValid(std::string* why) const;
};

/// What segmentScene did, for logs.
struct SegmentationReport {
  std::size_t table_inliers = 0;     ///< points on the table plane
  std::size_t points_above = 0;      ///< points selected above the table
  std::size_t supervoxels = 0;       ///< LCCP only
  std::size_t raw_segments = 0;      ///< segments before dropping small ones
  std::size_t dropped_segments = 0;  ///< segments below min_segment_points
};

/// Segments `cloud` (frame C, m; labels, if any, are ignored and kept in the result's cloud):
/// fits the table to all finite points (normal towards the camera at the origin), selects the
/// points between min_height and max_height above it whose projection is inside the hull, and
/// splits them with options.method. Segments with at least min_segment_points points become
/// objects with ids 2, 3, ... in the order of their first point in the cloud; ObjectPoints::pixel
/// holds cloud indices for organized clouds (-1 otherwise). table_points are the plane's inliers;
/// gravity is gravityFromTable(table).
/// @throws InputError "<source>: <problem>" for invalid options, an inconsistent or all-NaN cloud,
///         no table ("no table: ..."), or nothing above the table ("no object above the table").
PointCloudScene segmentScene(PointCloud cloud, std::string source,
                             const SegmentationOptions& options,
                             SegmentationReport* report = nullptr);

}  // namespace cairn::perception
