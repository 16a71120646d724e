#include "cairn/core/table.h"

#include <cmath>

namespace cairn {

bool Table::containsProjection(const Eigen::Vector3d& p, double margin) const {
  if (hull.size() < 3) return true;
  const Eigen::Vector3d q = project(p);
  // Counter-clockwise around `normal`: inside iff left of (or within margin of) every edge.
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector3d& a = hull[i];
    const Eigen::Vector3d& b = hull[(i + 1) % hull.size()];
    const Eigen::Vector3d edge = b - a;
    const double len = edge.norm();
    if (len < 1e-12) continue;
    const double side = normal.dot(edge.cross(q - a)) / len;  // signed distance, + is inside
    if (side < -margin) return false;
  }
  return true;
}

std::string Table::problem() const {
  if (!normal.allFinite() || std::abs(normal.norm() - 1.0) > 1e-6) {
    return "table normal is not a finite unit vector";
  }
  if (!std::isfinite(offset)) return "table offset is not finite";
  for (const auto& v : hull) {
    if (!v.allFinite()) return "table hull has a non-finite vertex";
  }
  return {};
}

Eigen::Vector3d gravityFromTable(const Table& table) {
  return -kStandardGravity * table.normal.normalized();
}

Eigen::Vector3d defaultGravity() { return Eigen::Vector3d(0.0, 0.0, -kStandardGravity); }

}  // namespace cairn
