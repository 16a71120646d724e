#pragma once
// Scoring a hypothesis on an object's points: inliers and the truncated sum of squared surface
// distances (MSAC). Tight loops per type; frame C, metres.

#include <Eigen/Core>
#include <vector>

#include "cairn/core/primitive.h"

namespace cairn::perception::detail {

/// The points a hypothesis is scored on, stored by coordinate (single precision, relative to
/// their centroid `origin()`) for vectorized loops.
class ScoringPoints {
 public:
  explicit ScoringPoints(const std::vector<Eigen::Vector3d>& points);
  std::size_t size() const { return x_.size(); }
  const Eigen::Vector3d& origin() const { return origin_; }
  const float* x() const { return x_.data(); }
  const float* y() const { return y_.data(); }
  const float* z() const { return z_.data(); }

 private:
  Eigen::Vector3d origin_;
  std::vector<float> x_, y_, z_;
};

/// The score of a hypothesis.
struct Score {
  int inliers = 0;   ///< points with surface distance below τ
  double sse = 0.0;  ///< Σ min(d², τ²), m²
};

/// Scores `primitive` on `points` with inlier threshold / truncation `tau` (m). The distance is
/// the unsigned distance to the solid's surface (faces, side and caps).
Score scorePrimitive(const Primitive& primitive, const ScoringPoints& points, double tau);

}  // namespace cairn::perception::detail
