#pragma once
// Internal: signed distance and contact normal of two convex bodies (see contact_detector.h for
// the method). FCL is used only in narrow_phase.cpp.

#include <Eigen/Core>
#include <limits>

#include "convex_body.h"

namespace cairn::reasoning::detail {

/// The best separating direction found and its separation.
struct Separation {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, from a into b
  double distance = 0.0;     ///< separation along normal: gap (> 0) or minus penetration depth
  bool has_witness = false;  ///< witness points known (closest points when apart)
  Eigen::Vector3d witness_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d witness_b = Eigen::Vector3d::Zero();
  bool exact = false;  ///< distance is exact (otherwise a lower bound from a local search)
};

/// Table (a) against an object (b): normal = table normal, distance = height of b's lowest
/// point above the plane.
Separation tableSeparation(const ConvexBody& table, const ConvexBody& b);

/// Object a against object b. `refine` forces the local search even for exact pair types
/// (used when the features along the analytic axis do not face each other). `apart_at`: once
/// a separating direction with a gap >= apart_at is found, that lower bound is returned without
/// the witness and local searches (they can only raise it); the default searches fully.
Separation objectSeparation(const ConvexBody& a, const ConvexBody& b, bool refine = false,
                            double apart_at = std::numeric_limits<double>::infinity());

}  // namespace cairn::reasoning::detail
