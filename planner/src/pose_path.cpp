#include "cairn/planner/pose_path.h"

#include <algorithm>
#include <cmath>

#include "cairn/core/precondition.h"

namespace cairn::planner {

Eigen::Isometry3d interpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                                  double t) {
  const Eigen::Quaterniond qa(a.linear());
  const Eigen::Quaterniond qb(b.linear());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = qa.slerp(t, qb).normalized().toRotationMatrix();
  X.translation() = (1.0 - t) * a.translation() + t * b.translation();
  return X;
}

double rotationAngle(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Quaterniond qa(a.linear());
  const Eigen::Quaterniond qb(b.linear());
  return qa.angularDistance(qb);
}

double poseDisplacement(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double radius) {
  return (b.translation() - a.translation()).norm() + radius * rotationAngle(a, b);
}

double pathLength(const std::vector<Eigen::Isometry3d>& waypoints, double radius) {
  double length = 0.0;
  for (size_t i = 1; i < waypoints.size(); ++i) {
    length += poseDisplacement(waypoints[i - 1], waypoints[i], radius);
  }
  return length;
}

std::vector<Eigen::Isometry3d> densifyPath(const std::vector<Eigen::Isometry3d>& waypoints,
                                           double radius, double max_step) {
  requirePrecondition(max_step > 0.0, "densifyPath: max_step > 0");
  requirePrecondition(radius >= 0.0, "densifyPath: radius >= 0");
  std::vector<Eigen::Isometry3d> out;
  if (waypoints.empty()) return out;
  out.push_back(waypoints.front());
  for (size_t i = 1; i < waypoints.size(); ++i) {
    const double d = poseDisplacement(waypoints[i - 1], waypoints[i], radius);
    const int n = std::max(1, static_cast<int>(std::ceil(d / max_step)));
    for (int k = 1; k < n; ++k) {
      out.push_back(interpolatePose(waypoints[i - 1], waypoints[i], static_cast<double>(k) / n));
    }
    out.push_back(waypoints[i]);
  }
  return out;
}

}  // namespace cairn::planner
