// Re-perception keeps the previous table (cairn/pipeline/reperception.h,
// sceneFromCloudKeepingTable).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "cairn/core/error.h"
#include "cairn/perception/table_fitter.h"
#include "cairn/pipeline/pipeline.h"
#include "cairn/pipeline/reperception.h"

namespace cairn::pipeline {
namespace {

/// Whether `points` (the new table points, frame C) still lie on `table`: enough of them within
/// `threshold` of its plane, their least-squares plane within the tolerance over its hull, and
/// their hull within its hull grown by `threshold`. One pass over the points (sums about the
/// first one); the hull of every 4th of the points on the plane (a new extent is a region, not
/// a point).
bool stillTheTable(const Table& table, const std::vector<Eigen::Vector3f>& points,
                   double threshold, const ReperceptionOptions& reuse) {
  constexpr std::size_t kHullStride = 4;
  std::vector<Eigen::Vector3f> hull_points;
  hull_points.reserve(points.size() / kHullStride + 1);
  Eigen::Vector3d ref = Eigen::Vector3d::Zero(), sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum2 = Eigen::Matrix3d::Zero();
  std::size_t finite = 0, on = 0;
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) continue;
    ++finite;
    const Eigen::Vector3d q = p.cast<double>();
    if (std::abs(table.height(q)) > threshold) continue;
    if (on == 0) ref = q;
    const Eigen::Vector3d d = q - ref;
    sum += d;
    sum2 += d * d.transpose();
    if (on % kHullStride == 0) hull_points.push_back(p);
    ++on;
  }
  if (on < 3 || static_cast<double>(on) < reuse.min_table_inliers * static_cast<double>(finite)) {
    return false;
  }
  const double n = static_cast<double>(on);
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Vector3d centroid = ref + mean;
  const Eigen::Matrix3d scatter = sum2 - n * mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const Eigen::Vector3d normal = eig.eigenvectors().col(0);
  // The least-squares plane's height at the previous table's hull (its plane's points).
  std::vector<Eigen::Vector3d> corners = table.hull;
  if (corners.empty()) corners.push_back(table.project(centroid));
  for (const Eigen::Vector3d& h : corners) {
    if (std::abs(normal.dot(h - centroid)) > reuse.table_tolerance) return false;
  }
  // No new extent: every vertex of the new points' hull within the previous hull.
  if (table.hull.size() >= 3) {
    for (const Eigen::Vector3d& v : perception::projectedConvexHull(table, hull_points)) {
      if (!table.containsProjection(v, threshold)) return false;
    }
  }
  return true;
}

}  // namespace

perception::PointCloudScene sceneFromCloudKeepingTable(PointCloud cloud, std::string source,
                                                       const Table& previous_table,
                                                       const PipelineOptions& options,
                                                       const ReperceptionOptions& reuse,
                                                       bool* table_kept) {
  std::string why;
  if (!reuse.isValid(&why)) throw InputError("reperception options: " + why);
  if (table_kept) *table_kept = false;
  if (options.load.labels != perception::LabelScheme::kMosd || !previous_table.problem().empty()) {
    return sceneFromCloud(std::move(cloud), std::move(source), options);
  }
  PipelineOptions given = options;
  given.load.given_table = previous_table;
  perception::PointCloudScene scene = sceneFromCloud(std::move(cloud), source, given);
  if (stillTheTable(previous_table, scene.table_points, options.load.table.distance_threshold,
                    reuse)) {
    if (table_kept) *table_kept = true;
    return scene;
  }
  return sceneFromCloud(std::move(scene.cloud), std::move(source), options);
}

}  // namespace cairn::pipeline
