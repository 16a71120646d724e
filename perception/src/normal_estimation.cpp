#include "normal_estimation.h"

#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

namespace cairn::internal {

namespace {

// The plane of a neighbourhood: the eigenvector of the smallest eigenvalue of its covariance,
// turned towards the camera at the origin; curvature λ0 / (λ0 + λ1 + λ2).
PointNormal planeOf(const Eigen::Matrix3d& scatter, const Eigen::Vector3d& at) {
  PointNormal out;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(scatter);
  const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(0.0);
  const double sum = lambda.sum();
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (!(sum > 0.0) || !n.allFinite() || n.norm() < 0.5) return out;
  n.normalize();
  if (n.dot(-at) < 0.0) n = -n;
  out.normal = n;
  out.curvature = lambda(0) / sum;
  out.valid = true;
  return out;
}

// Radius neighbourhoods on a uniform grid of cells `radius` wide: the points sorted by cell, a
// cell key that makes the three cells along z of one (x, y) column consecutive, so a query reads
// nine key ranges.
class CellGrid {
 public:
  CellGrid(const std::vector<Eigen::Vector3f>& points, double radius) : points_(points) {
    lo_ = points.front().cast<double>();
    Eigen::Vector3d hi = lo_;
    for (const Eigen::Vector3f& p : points) {
      lo_ = lo_.cwiseMin(p.cast<double>());
      hi = hi.cwiseMax(p.cast<double>());
    }
    // Cells at least `radius` wide (a neighbour is at most one cell away), and at most 2^20 of
    // them per axis however far apart the points are; two cells of margin on each side.
    const double cell = std::max(radius, (hi - lo_).maxCoeff() / static_cast<double>(1 << 20));
    inv_cell_ = 1.0 / cell;
    lo_ -= Eigen::Vector3d::Constant(2.0 * cell);
    for (int a = 0; a < 3; ++a)
      dims_[a] = static_cast<std::int64_t>((hi[a] - lo_[a]) * inv_cell_) + 3;
    order_.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      order_.push_back({key(cellOf(points[i].cast<double>())), static_cast<int>(i)});
    std::sort(order_.begin(), order_.end());
  }

  // Calls f(point index) for every point within `radius` of q (squared distance < r2).
  template <typename F>
  void forEachWithin(const Eigen::Vector3d& q, double r2, F&& f) const {
    const std::array<std::int64_t, 3> c = cellOf(q);
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::int64_t first = key({c[0] + dx, c[1] + dy, c[2] - 1});
        const std::int64_t last = key({c[0] + dx, c[1] + dy, c[2] + 1});
        auto it = std::lower_bound(order_.begin(), order_.end(), std::make_pair(first, -1));
        for (; it != order_.end() && it->first <= last; ++it) {
          const Eigen::Vector3d p = points_[static_cast<std::size_t>(it->second)].cast<double>();
          if ((p - q).squaredNorm() < r2) f(p);
        }
      }
    }
  }

 private:
  std::array<std::int64_t, 3> cellOf(const Eigen::Vector3d& p) const {
    std::array<std::int64_t, 3> c{};
    for (int a = 0; a < 3; ++a) {
      const auto i = static_cast<std::int64_t>((p[a] - lo_[a]) * inv_cell_);
      c[a] = std::clamp<std::int64_t>(i, 1, dims_[a] - 2);
    }
    return c;
  }
  std::int64_t key(const std::array<std::int64_t, 3>& c) const {
    return (c[0] * dims_[1] + c[1]) * dims_[2] + c[2];
  }

  const std::vector<Eigen::Vector3f>& points_;
  double inv_cell_ = 1.0;
  Eigen::Vector3d lo_;
  std::array<std::int64_t, 3> dims_{};
  std::vector<std::pair<std::int64_t, int>> order_;  // (cell key, point index), sorted
};

std::vector<PointNormal> radiusNormals(const std::vector<Eigen::Vector3f>& points,
                                       const std::vector<int>& query, double radius) {
  std::vector<PointNormal> out(query.size());
  const CellGrid grid(points, radius);
  const double r2 = radius * radius;
  for (std::size_t i = 0; i < query.size(); ++i) {
    const Eigen::Vector3d q = points[static_cast<std::size_t>(query[i])].cast<double>();
    // Moments of the offsets from q (centimetres, not metres from the camera: no cancellation).
    int count = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
    grid.forEachWithin(q, r2, [&](const Eigen::Vector3d& p) {
      const Eigen::Vector3d d = p - q;
      ++count;
      sum += d;
      second.noalias() += d * d.transpose();
    });
    if (count < 3) continue;
    const Eigen::Vector3d mean = sum / count;
    out[i] = planeOf(second / count - mean * mean.transpose(), q);
  }
  return out;
}

// k nearest neighbours: PCL's NormalEstimation on a kd-tree.
std::vector<PointNormal> nearestNormals(const std::vector<Eigen::Vector3f>& points,
                                        const std::vector<int>& query, int neighbors) {
  std::vector<PointNormal> out(query.size());
  pcl::PointCloud<pcl::PointXYZ>::Ptr surface(new pcl::PointCloud<pcl::PointXYZ>);
  surface->reserve(points.size());
  for (const Eigen::Vector3f& p : points) surface->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::PointCloud<pcl::PointXYZ>::Ptr input(new pcl::PointCloud<pcl::PointXYZ>);
  input->reserve(query.size());
  for (int i : query) input->push_back((*surface)[static_cast<std::size_t>(i)]);

  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimator;
  estimator.setInputCloud(input);
  estimator.setSearchSurface(surface);
  estimator.setSearchMethod(tree);
  estimator.setKSearch(neighbors);
  estimator.setViewPoint(0.0f, 0.0f, 0.0f);
  pcl::PointCloud<pcl::Normal> normals;
  estimator.compute(normals);
  for (std::size_t i = 0; i < query.size() && i < normals.size(); ++i) {
    const pcl::Normal& n = normals[i];
    const Eigen::Vector3d v(n.normal_x, n.normal_y, n.normal_z);
    if (!v.allFinite() || !std::isfinite(n.curvature) || v.norm() < 0.5) continue;
    out[i].normal = v.normalized();
    out[i].curvature = n.curvature;
    out[i].valid = true;
  }
  return out;
}

}  // namespace

std::vector<PointNormal> estimateNormals(const std::vector<Eigen::Vector3f>& points,
                                         const std::vector<int>& query, double radius,
                                         int neighbors) {
  if (points.size() < 3 || query.empty()) return std::vector<PointNormal>(query.size());
  if (neighbors > 0) return nearestNormals(points, query, neighbors);
  return radiusNormals(points, query, radius);
}

}  // namespace cairn::internal
