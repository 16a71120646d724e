#include "cairn/perception/table_fitter.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "cairn/core/error.h"
#include "cairn/core/random.h"

namespace cairn::perception {

bool TableFitOptions::isValid(std::string* why) const {
  auto bad = [&](const char* reason) {
    if (why) *why = reason;
    return false;
  };
  if (!(std::isfinite(distance_threshold) && distance_threshold > 0)) {
    return bad("table distance_threshold must be a positive number of metres");
  }
  if (max_iterations < 1) return bad("table max_iterations must be >= 1");
  if (min_inliers < 3) return bad("table min_inliers must be >= 3");
  return true;
}

namespace {

double cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Drops the points strictly inside the polygon of the extreme points in eight directions
// (Akl-Toussaint): they cannot be hull vertices, and on a table most points are such.
// Directions, counter-clockwise: +x, +(x+y), +y, +(y-x), -x, -(x+y), -y, -(y-x); the dot
// products with (±1, 0), (±1, ±1), ... are these sums exactly. Each extreme is the first point
// of greatest value, found in one pass.
void dropInterior(std::vector<Eigen::Vector2d>& p) {
  if (p.size() < 64) return;
  std::array<double, 4> hi, lo;
  std::array<std::size_t, 4> hi_at{}, lo_at{};
  auto keys = [](const Eigen::Vector2d& q) {
    return std::array<double, 4>{q.x(), q.x() + q.y(), q.y(), q.y() - q.x()};
  };
  hi = lo = keys(p.front());
  for (std::size_t i = 1; i < p.size(); ++i) {
    const std::array<double, 4> k = keys(p[i]);
    for (int d = 0; d < 4; ++d) {
      if (k[d] > hi[d]) hi[d] = k[d], hi_at[d] = i;
      if (k[d] < lo[d]) lo[d] = k[d], lo_at[d] = i;
    }
  }
  std::array<Eigen::Vector2d, 8> extreme;
  for (int d = 0; d < 4; ++d) {
    extreme[d] = p[hi_at[d]];
    extreme[d + 4] = p[lo_at[d]];
  }
  // The extremes in angular order of their directions form a convex polygon (counter-clockwise,
  // possibly with repeated vertices); a point strictly left of every proper edge is inside it.
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> edges;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector2d& a = extreme[k];
    const Eigen::Vector2d& b = extreme[(k + 1) % 8];
    if (a != b) edges.emplace_back(a, b);
  }
  if (edges.size() < 3) return;
  auto inside = [&](const Eigen::Vector2d& q) {
    for (const auto& [a, b] : edges)
      if (cross2(a, b, q) <= 0) return false;
    return true;
  };
  p.erase(std::remove_if(p.begin(), p.end(), inside), p.end());
}

// Andrew's monotone chain: counter-clockwise hull without collinear points.
std::vector<Eigen::Vector2d> convexHull2d(std::vector<Eigen::Vector2d> p) {
  dropInterior(p);
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross2(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);
  return hull;
}

}  // namespace

std::vector<Eigen::Vector3d> projectedConvexHull(const Table& table,
                                                 const std::vector<Eigen::Vector3f>& points) {
  const Eigen::Vector3d n = table.normal.normalized();
  // u x v = n, so counter-clockwise in (u, v) is counter-clockwise around n.
  const Eigen::Vector3d u = n.unitOrthogonal();
  const Eigen::Vector3d v = n.cross(u);
  std::vector<Eigen::Vector2d> flat;
  flat.reserve(points.size());
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d q = p.cast<double>();
    flat.emplace_back(u.dot(q), v.dot(q));
  }
  const std::vector<Eigen::Vector2d> hull = convexHull2d(std::move(flat));
  const Eigen::Vector3d origin = -table.offset * n;  // the plane point closest to the origin
  std::vector<Eigen::Vector3d> out;
  out.reserve(hull.size());
  for (const Eigen::Vector2d& h : hull) out.push_back(origin + h.x() * u + h.y() * v);
  return out;
}

TableFit fitTablePlane(const std::vector<Eigen::Vector3f>& points_C,
                       const std::vector<Eigen::Vector3f>& object_points_C,
                       const TableFitOptions& options) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("table fit options: " + why);

  // Finite points in a seeded random order: PCL's RANSAC uses a fixed internal seed, so the
  // order is what `seed` changes.
  std::vector<int> order;
  order.reserve(points_C.size());
  for (std::size_t i = 0; i < points_C.size(); ++i) {
    if (points_C[i].allFinite()) order.push_back(static_cast<int>(i));
  }
  if (order.size() < static_cast<std::size_t>(options.min_inliers)) {
    throw InputError("no table: " + std::to_string(order.size()) +
                     " finite table points, at least " + std::to_string(options.min_inliers) +
                     " needed");
  }
  Rng rng(options.seed);
  for (std::size_t i = order.size() - 1; i > 0; --i) {
    std::swap(order[i], order[rng() % (i + 1)]);
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(order.size());
  for (int i : order) {
    const Eigen::Vector3f& p = points_C[i];
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }

  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setOptimizeCoefficients(true);  // least squares on the inliers, then inliers re-selected
  seg.setDistanceThreshold(options.distance_threshold);
  seg.setMaxIterations(options.max_iterations);
  seg.setNumberOfThreads(-1);  // single-threaded: deterministic
  seg.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  if (coefficients.values.size() != 4 ||
      inliers.indices.size() < static_cast<std::size_t>(options.min_inliers)) {
    throw InputError("no table: the best plane has " + std::to_string(inliers.indices.size()) +
                     " inliers, at least " + std::to_string(options.min_inliers) + " needed");
  }

  Eigen::Vector3d normal(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  double offset = coefficients.values[3];
  const double norm = normal.norm();
  if (!(norm > 0) || !std::isfinite(norm) || !std::isfinite(offset)) {
    throw InputError("no table: the plane fit is degenerate");
  }
  normal /= norm;
  offset /= norm;

  // Orientation: towards most object points, else towards the origin (the camera).
  long above = 0, below = 0;
  for (const Eigen::Vector3f& p : object_points_C) {
    if (!p.allFinite()) continue;
    const double h = normal.dot(p.cast<double>()) + offset;
    if (h > options.distance_threshold) ++above;
    if (h < -options.distance_threshold) ++below;
  }
  const bool flip = (above != below) ? (below > above) : (offset < 0);
  if (flip) {
    normal = -normal;
    offset = -offset;
  }

  TableFit fit;
  fit.table.normal = normal;
  fit.table.offset = offset;
  // The inliers in point order (PCL reports them in the shuffled order).
  std::vector<char> is_inlier(points_C.size(), 0);
  for (int k : inliers.indices) is_inlier[static_cast<std::size_t>(order[k])] = 1;
  fit.inliers.reserve(inliers.indices.size());
  std::vector<Eigen::Vector3f> inlier_points;
  inlier_points.reserve(inliers.indices.size());
  for (std::size_t i = 0; i < points_C.size(); ++i) {
    if (!is_inlier[i]) continue;
    fit.inliers.push_back(static_cast<int>(i));
    inlier_points.push_back(points_C[i]);
  }
  fit.table.hull = projectedConvexHull(fit.table, inlier_points);
  return fit;
}

Table fitTable(const std::vector<Eigen::Vector3f>& points_C,
               const std::vector<Eigen::Vector3f>& object_points_C,
               const TableFitOptions& options) {
  return fitTablePlane(points_C, object_points_C, options).table;
}

}  // namespace cairn::perception
