#pragma once
/// @file
/// The result of perception: the table and a distribution over each object's primitive.
/// Versioned JSON form documented in docs/probabilistic-scene.md.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cairn/core/json.h"
#include "cairn/core/random.h"
#include "cairn/core/scene.h"
#include "cairn/core/table.h"
#include "cairn/perception/primitive_distribution.h"

namespace cairn::perception {
using cairn::toJson;  // core's overloads stay visible beside this library's

/// One object of the probabilistic scene.
struct ObjectDistribution {
  int id = 0;                          ///< object id (mOSD: label / 10)
  int point_count = 0;                 ///< finite points of the object
  bool fit = false;                    ///< false: could not be fitted, see `problem`
  std::string problem;                 ///< why it is unfit (empty when fit)
  PrimitiveDistribution distribution;  ///< valid when fit
  /// The classic RANSAC answer: the single hypothesis with the most inliers (baselines use it).
  std::optional<Primitive> best;
};

/// The probabilistic scene in frame C, the camera frame of its cloud (x right, y down, z forward).
struct ProbabilisticScene {
  static constexpr const char* kFormat = "cairn-probabilistic-scene/1";
  std::string source;
  Table table;
  Eigen::Vector3d gravity = defaultGravity();  ///< m/s^2, frame C; fit() copies the cloud's
  std::vector<ObjectDistribution> objects;     ///< sorted by id

  /// A concrete scene with one sample per fitted object (unfit objects are left out).
  Scene sample(Rng& rng) const;
  /// The same with the objects' reach alternatives when `reach` (PrimitiveDistribution::sample(
  /// rng, reach)): the prior of the standing-scene model. sample(rng, false) is sample(rng).
  Scene sample(Rng& rng, bool reach) const;
  /// The concrete scene of each fitted object's best hypothesis (the baselines' input).
  Scene bestScene() const;
  /// The concrete scene of each fitted object's most likely mean primitive.
  Scene meanScene() const;
};

nlohmann::json toJson(const ProbabilisticScene& scene);
/// @throws InputError naming the field when the document is malformed or of another format.
ProbabilisticScene probabilisticSceneFromJson(const nlohmann::json& j);

}  // namespace cairn::perception
