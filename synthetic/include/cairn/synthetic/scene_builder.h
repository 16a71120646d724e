#pragma once
/// @file
/// SceneBuilder: table-top scenes built object by object (tests, examples, benchmarks).
///
/// World frame W: the table top is the plane z = 0 with upward normal +z, its hull a rectangle
/// centred at the origin; gravity (0, 0, -9.81) m/s^2; metres, radians. Objects get ids 2, 3, ...
/// in the order they are added. The resting helpers place an object so that it touches what it
/// rests on exactly (zero gap); they do not check for overlaps with other objects.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cairn/core/scene.h"
#include "cairn/synthetic/camera.h"

namespace cairn::synthetic {

/// Builds a world-frame scene object by object (see the file comment).
class SceneBuilder {
 public:
  /// A table of `length` (along x) by `width` (along y), m.
  /// @throws InputError unless both are positive and finite.
  explicit SceneBuilder(double length = 1.2, double width = 0.8);

  /// A box of full edge lengths `size` (m, along its local x, y, z) at pose X_WB (box centre and
  /// orientation). Returns its id. @throws InputError for a non-positive size.
  int addBox(const Eigen::Vector3d& size, const Eigen::Isometry3d& X_WB);
  /// A cylinder of `radius` and full `height` (m) whose axis is the local z of pose X_WY (centre
  /// at the pose's origin). Returns its id. @throws InputError for a non-positive size.
  int addCylinder(double radius, double height, const Eigen::Isometry3d& X_WY);
  /// A sphere of `radius` (m) centred at center_W. Returns its id.
  /// @throws InputError for a non-positive radius.
  int addSphere(double radius, const Eigen::Vector3d& center_W);

  /// A box standing on the table (local z up) with its centre above (x, y), turned by `yaw` (rad)
  /// about +z. Returns its id.
  int addBoxOnTable(const Eigen::Vector3d& size, double x, double y, double yaw = 0.0);
  /// An upright cylinder standing on one cap above (x, y). Returns its id.
  int addUprightCylinderOnTable(double radius, double height, double x, double y);
  /// A cylinder lying on its side above (x, y), its axis along (cos yaw, sin yaw, 0).
  int addLyingCylinderOnTable(double radius, double height, double x, double y, double yaw = 0.0);
  /// A sphere resting on the table above (x, y). Returns its id.
  int addSphereOnTable(double radius, double x, double y);

  /// A box (local z up) resting on the top of the axis-aligned bounds of object `support_id`,
  /// its centre offset by (dx, dy) from the support's centre in x, y and turned by `yaw`.
  /// Exact contact for supports whose top is flat and horizontal (boxes with a vertical axis,
  /// upright cylinders). @throws InputError for an unknown id.
  int addBoxOn(int support_id, const Eigen::Vector3d& size, double dx = 0.0, double dy = 0.0,
               double yaw = 0.0);
  /// An upright cylinder resting on the top of object `support_id` (as addBoxOn).
  int addUprightCylinderOn(int support_id, double radius, double height, double dx = 0.0,
                           double dy = 0.0);

  /// Height of the top of object `id`'s axis-aligned bounds above the table, m.
  /// @throws InputError for an unknown id.
  double topOf(int id) const;

  /// The scene built so far (world frame).
  const Scene& scene() const { return scene_; }

 private:
  int add(const Primitive& primitive);

  Scene scene_;
  int next_id_ = 2;
};

/// A pose turned by `yaw` (rad) about +z at `position` (m).
Eigen::Isometry3d poseXYZYaw(const Eigen::Vector3d& position, double yaw);

}  // namespace cairn::synthetic
