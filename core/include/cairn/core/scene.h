#pragma once
/// @file
/// A concrete scene: the table (fixed) and the objects as concrete primitives. This is what the
/// deterministic support analysis, the renderer and the physics simulation work on; perception's
/// ProbabilisticScene yields concrete scenes by sampling.

#include <Eigen/Core>
#include <vector>

#include "cairn/core/primitive.h"
#include "cairn/core/table.h"

namespace cairn {

/// The id the table has wherever an object id is expected (support edges, contacts).
inline constexpr int kTableId = 1;

/// Uniform density used to turn volumes into masses, kg/m^3 (about that of packaged goods).
inline constexpr double kDefaultDensity = 400.0;

/// One object of a concrete scene. Ids follow the mOSD scheme: objects are numbered from 2.
struct SceneObject {
  int id = 2;
  Primitive primitive;
};

/// A concrete scene in its frame C: the camera frame of the cloud it was perceived from (x right,
/// y down, z forward, metres), or for synthetic scenes the world frame W (z up). `gravity` is in
/// m/s^2 in the same frame: gravityFromTable(table) for perceived scenes; the default,
/// defaultGravity(), matches the default table.
struct Scene {
  Table table;
  Eigen::Vector3d gravity = defaultGravity();
  std::vector<SceneObject> objects;

  /// Index into `objects` of the object with this id, or -1.
  int indexOf(int id) const;
};

}  // namespace cairn
