#pragma once
// Surface normals of an object's points: the plane of each query point's neighbourhood (PCA).
// Radius neighbourhoods come from a uniform cell grid (a kd-tree per object, PCL's
// NormalEstimation, spent 43% of fitScene's time on mOSD test57 in radius searches); k-nearest
// neighbourhoods from PCL's NormalEstimation.

#include <Eigen/Core>
#include <vector>

namespace cairn::perception::detail {

/// A normal and its surface variation (PCL "curvature": λ0 / (λ0 + λ1 + λ2)).
struct PointNormal {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit, towards the camera; zero if unknown
  double curvature = 0.0;
  bool valid = false;
};

/// Normals at points[query[i]] from the neighbours among all `points` (frame C, m): the k nearest
/// when `neighbors` > 0, else those within `radius`. Normals point towards the camera (origin).
/// Points with fewer than 3 neighbours (themselves included) get valid = false.
std::vector<PointNormal> estimateNormals(const std::vector<Eigen::Vector3f>& points,
                                         const std::vector<int>& query, double radius,
                                         int neighbors);

}  // namespace cairn::perception::detail
