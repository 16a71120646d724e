#pragma once
/// @file
/// The supporting table: a plane with a polygonal extent, the fixed ground body of a scene.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace cairn {

/// The table top in the scene frame (normally the camera frame C), metres.
/// The plane is {p : normal·p + offset = 0}; `normal` is the unit upward normal, the one that
/// points to the objects' side. `hull` is the convex hull of the table's points projected onto
/// the plane, counter-clockwise seen from above (around `normal`); it may be empty when the
/// extent is unknown, in which case the table is treated as unbounded.
struct Table {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  std::vector<Eigen::Vector3d> hull;

  /// Height of p above the plane along `normal`, m (negative below).
  double height(const Eigen::Vector3d& p) const { return normal.dot(p) + offset; }
  /// p projected onto the plane.
  Eigen::Vector3d project(const Eigen::Vector3d& p) const { return p - height(p) * normal; }
  /// Whether p's projection lies inside the hull grown by `margin` m (true when no hull).
  bool containsProjection(const Eigen::Vector3d& p, double margin = 0.0) const;
  /// Empty if usable (unit finite normal, finite offset, finite hull); otherwise the reason.
  std::string problem() const;
};

/// Standard gravity, m/s^2: the magnitude of every gravity cairn derives.
inline constexpr double kStandardGravity = 9.81;

/// Gravity of magnitude kStandardGravity m/s^2 pointing against the table's upward normal, in the
/// table's frame. This is the gravity of every scene perceived from a cloud (frame C, the camera).
Eigen::Vector3d gravityFromTable(const Table& table);

/// The one default gravity of cairn's scene structs (Scene, PointCloudScene, ProbabilisticScene,
/// PlanningScene): gravityFromTable(Table{}) = (0, 0, -kStandardGravity) m/s^2, so that a default
/// scene's gravity agrees with its default table (normal +z). Scenes from clouds replace it by
/// gravityFromTable(fitted table); synthetic world scenes (z up) keep it.
Eigen::Vector3d defaultGravity();

}  // namespace cairn
