#pragma once
/// @file
/// A contact between two bodies of a concrete scene (cairn/core/scene.h): the table (kTableId)
/// or objects (ids >= 2).

#include <Eigen/Core>
#include <vector>

namespace cairn::reasoning {

/// The contact region of two bodies that touch, nearly touch (closer than
/// ContactOptions::delta) or penetrate.
///
/// The region is planar: `points` are the vertices of the convex contact polygon (or the end
/// points of a contact segment, or a single point) on the contact plane, which is perpendicular
/// to `normal` and lies midway between the two surfaces. The static-equilibrium check applies
/// friction cones at these points. Frame: the scene frame (normally the camera frame C), metres.
struct Contact {
  int body_a = 1;                       ///< first body: kTableId or an object id; body_a < body_b
  int body_b = 2;                       ///< second body: an object id
  std::vector<Eigen::Vector3d> points;  ///< p_C of the region's vertices, m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, from body_a into body_b
  double distance = 0.0;  ///< signed gap along `normal`, m: > 0 apart, < 0 penetration depth

  /// Whether `id` is one of the two bodies.
  bool involves(int id) const { return body_a == id || body_b == id; }
  /// The other body of the contact (`id` must be one of the two).
  int other(int id) const { return id == body_a ? body_b : body_a; }
};

}  // namespace cairn::reasoning
