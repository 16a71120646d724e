#include "cairn/core/primitive_extent.h"

#include <algorithm>
#include <cmath>

namespace cairn {

double halfWidthAlong(const Primitive& p, const Eigen::Vector3d& direction) {
  const Eigen::Vector3d n = direction.normalized();
  if (const Box* b = p.box()) {
    const Eigen::Matrix3d R = b->R_CB.normalized().toRotationMatrix();
    return 0.5 * (R.transpose() * n).cwiseAbs().dot(b->size);
  }
  if (const Cylinder* c = p.cylinder()) {
    // The caps' extent along n plus the rim's: r sqrt(1 - cos^2) of a disc tilted by the angle.
    const double cos_a = std::min(1.0, std::abs(c->axis.normalized().dot(n)));
    return 0.5 * c->height * cos_a + c->radius * std::sqrt(std::max(0.0, 1.0 - cos_a * cos_a));
  }
  return p.sphere()->radius;
}

double lowestHeightAbove(const Primitive& p, const Table& table) {
  return table.height(p.center()) - halfWidthAlong(p, table.normal);
}

}  // namespace cairn
