#pragma once
// Internal: the bodies of a scene as convex sets with support functions and contact features.
// Frame: the scene frame, metres.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "cairn/core/primitive.h"
#include "cairn/core/table.h"

namespace cairn::reasoning::detail {

/// One body: the table (a half-space below its plane, bounded laterally by its hull) or a
/// box / cylinder / sphere.
struct ConvexBody {
  enum class Kind { kTable, kBox, kCylinder, kSphere };
  Kind kind = Kind::kBox;
  int id = 0;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();    ///< box: columns are the box axes
  Eigen::Vector3d half = Eigen::Vector3d::Zero();     ///< box half extents
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();    ///< cylinder axis (unit)
  double radius = 0.0;                                ///< cylinder, sphere
  double half_height = 0.0;                           ///< cylinder
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< table: upward unit normal
  double offset = 0.0;                                ///< table: plane normal·x + offset = 0
  Eigen::AlignedBox3d bounds;                         ///< objects only

  /// h(u) = max over the body of u·x (objects only; u need not be unit).
  double support(const Eigen::Vector3d& u) const;
  /// h(u) and h(-u) from one evaluation of their shared terms (negating u negates the centre's
  /// dot product exactly and leaves the other terms as they are): *at_u is support(u) to the
  /// last bit.
  void supportPair(const Eigen::Vector3d& u, double* at_u, double* at_minus_u) const;
  /// A point x of the body with u·x = h(u) (objects only).
  Eigen::Vector3d supportPoint(const Eigen::Vector3d& u) const;
  /// A length scale: the largest distance from the centre to the surface.
  double boundingRadius() const;
};

ConvexBody makeObjectBody(int id, const Primitive& primitive);
/// makeObjectBody(id, primitive).boundingRadius(), without building the body.
double boundingRadius(const Primitive& primitive);
ConvexBody makeTableBody(int id, const Table& table);


// Inline: the narrow phase's searches evaluate these thousands of times per scene.
inline void ConvexBody::supportPair(const Eigen::Vector3d& u, double* at_u,
                                     double* at_minus_u) const {
  const double cu = center.dot(u);
  switch (kind) {
    case Kind::kBox: {
      const double t0 = half.x() * std::abs(R.col(0).dot(u));
      const double t1 = half.y() * std::abs(R.col(1).dot(u));
      const double t2 = half.z() * std::abs(R.col(2).dot(u));
      *at_u = cu + t0 + t1 + t2;
      *at_minus_u = -cu + t0 + t1 + t2;
      return;
    }
    case Kind::kCylinder: {
      const double ua = axis.dot(u);
      const double perp2 = std::max(0.0, u.squaredNorm() - ua * ua);
      const double t0 = half_height * std::abs(ua);
      const double t1 = radius * std::sqrt(perp2);
      *at_u = cu + t0 + t1;
      *at_minus_u = -cu + t0 + t1;
      return;
    }
    case Kind::kSphere: {
      const double t0 = radius * u.norm();
      *at_u = cu + t0;
      *at_minus_u = -cu + t0;
      return;
    }
    case Kind::kTable:
      break;
  }
  *at_u = *at_minus_u = 0.0;
}

inline double ConvexBody::support(const Eigen::Vector3d& u) const {
  double at_u, at_minus_u;  // the unused half is dead code once inlined
  supportPair(u, &at_u, &at_minus_u);
  return at_u;
}

/// Separation of b from a along unit u (from a to b): min over b of u·y − max over a of u·x.
/// Positive: a plane perpendicular to u separates them by that gap. Objects only.
inline double separationAlong(const ConvexBody& a, const ConvexBody& b, const Eigen::Vector3d& u) {
  return -b.support(-u) - a.support(u);
}

/// An orthonormal basis (t1, t2) of the plane perpendicular to unit n. t1 follows the
/// projection of `hint` onto the plane when it is long enough (frame-independent bases),
/// otherwise a fixed construction.
void planeBasis(const Eigen::Vector3d& n, const Eigen::Vector3d& hint, Eigen::Vector3d* t1,
                Eigen::Vector3d* t2);

/// Tolerances of feature extraction.
struct FeatureTolerance {
  double cos_angle = 0.985;  ///< cos(feature angle)
  double sin_angle = 0.17;   ///< sin(feature angle)
  int cylinder_segments = 16;
  Eigen::Vector3d hint = Eigen::Vector3d::UnitZ();  ///< orients cap polygons (gravity)
};

/// Appends to `out` the points whose convex hull (projected along u) is the body's contact
/// feature along unit u: the part within `window` of its extreme point along u, or the whole
/// face that nearly faces u (see contact_detector.h). Objects only.
void appendFeature(const ConvexBody& body, const Eigen::Vector3d& u, double window,
                   const FeatureTolerance& tol, std::vector<Eigen::Vector3d>* out);

}  // namespace cairn::reasoning::detail
