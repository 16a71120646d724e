#pragma once
/// @file
/// What the grasp planner plans in: the table, gravity and, per object, the geometry it collides
/// with — the mean primitive of the object's most likely type and an inflation that covers the
/// uncertainty of its position.
///
/// Inflation. For a ProbabilisticScene object the inflation is k σ, with σ the square root of the
/// largest eigenvalue of the 3 x 3 position (centre) block of the most likely type's covariance
/// and k = `sigma_multiplier` (2 by default: about 95 % of the positions along any direction),
/// plus a fixed `margin`, capped at `max_inflation`. An inflated box grows by the inflation on
/// every side, a cylinder in radius and at both caps, a sphere in radius: each contains the mean
/// primitive swept over every offset of at most the inflation.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cairn/core/primitive.h"
#include "cairn/core/scene.h"
#include "cairn/core/table.h"
#include "cairn/perception/probabilistic_scene.h"

namespace cairn::planner {

/// One object as the planner sees it (frame C, metres).
struct PlanningObject {
  int id = 2;            ///< object id (>= 2, the table is kTableId = 1)
  Primitive primitive;   ///< mean geometry of the most likely type
  double inflation = 0;  ///< m, >= 0: how much the primitive grows for collision checks
};

/// The scene of a grasp planning problem (frame C).
struct PlanningScene {
  std::string source;                                      ///< where it came from (for messages)
  Table table;                                             ///< the supporting table
  Eigen::Vector3d gravity = defaultGravity();               ///< m/s^2, frame C (core/table.h)
  std::vector<PlanningObject> objects;                     ///< sorted by id
  /// Objects of the source scene the planner cannot see (not fitted by perception); listed so
  /// that callers can warn: nothing collides with them.
  std::vector<int> unmodelled;

  /// Index into `objects` of the object with this id, or -1.
  int indexOf(int id) const;
  /// Ids of `objects`, ascending.
  std::vector<int> objectIds() const;
  /// The concrete scene of the mean primitives (inflations dropped).
  Scene meanScene() const;
  /// Empty when usable: usable table, finite non-zero gravity, ids >= 2 distinct and sorted,
  /// usable primitives, finite inflations >= 0. Otherwise the first problem found.
  std::string problem() const;
};

/// How position uncertainty becomes inflation (see the file comment).
struct UncertaintyInflation {
  double sigma_multiplier = 2.0;  ///< k, >= 0
  double margin = 0.0;            ///< m added to every object, >= 0
  double max_inflation = 0.03;    ///< m, cap, >= margin

  /// True when every field is finite and in range; otherwise false with the reason in *why.
  bool isValid(std::string* why) const;
};

/// The inflation of one distribution (see the file comment), m.
/// @throws InputError when the distribution is empty or the options are invalid.
double positionInflation(const perception::PrimitiveDistribution& distribution,
                         const UncertaintyInflation& options = {});

/// The planning scene of a probabilistic scene: each fitted object's mostLikely() primitive with
/// its positionInflation; unfitted objects go to `unmodelled`.
/// @throws InputError when the options are invalid or the result is unusable
///         (PlanningScene::problem).
PlanningScene planningSceneFrom(const perception::ProbabilisticScene& scene,
                                const UncertaintyInflation& options = {});

/// The planning scene of a concrete scene with the same inflation (m, >= 0) for every object.
/// @throws InputError when the inflation is negative or the result is unusable.
PlanningScene planningSceneFrom(const Scene& scene, double inflation = 0.0,
                                const std::string& source = {});

}  // namespace cairn::planner
