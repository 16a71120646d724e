#pragma once
/// @file
/// The paper's per-object distribution over primitives: P(type) and, per type, a Gaussian
/// N(mean, covariance) over that type's state vector (see cairn/core/primitive.h).

#include <Eigen/Core>
#include <array>
#include <optional>

#include "cairn/core/primitive.h"
#include "cairn/core/random.h"

namespace cairn::perception {

/// The Gaussian of one type. Mean and covariance are in the state parameterization; the mean's
/// quaternion/axis is unit and aligned to the hypotheses' reference; the covariance is symmetric
/// positive semi-definite (regularized).
struct TypeGaussian {
  PrimitiveType type = PrimitiveType::kBox;
  Eigen::VectorXd mean;            ///< stateDimension(type)
  Eigen::MatrixXd covariance;      ///< stateDimension(type) squared
  int hypotheses = 0;              ///< number of RANSAC hypotheses of this type that were averaged
  double effective_samples = 0.0;  ///< Kish effective sample size of the Boltzmann weights
};

/// P(type) with one Gaussian per type that has hypotheses. A default-constructed distribution is
/// empty (all probabilities 0, no Gaussian); mostLikely() and sample() need a non-empty one.
///
/// Reach alternatives. A type whose hypotheses have hidden faces ending at a surface farther
/// than the snap distance (HiddenExtent::surface: a post whose top is hidden under a plank, a box
/// whose lower part is hidden behind another) has a second Gaussian, the same hypotheses with
/// those faces reaching their surface. The paper's distribution is the first Gaussian alone
/// (sample(rng)); the standing-scene model (sample(rng, true)) draws the reach Gaussian with
/// probability kReachPrior (the points cannot tell the two apart) and leaves the choice to the
/// condition that the sampled scene stands (cairn/reasoning/support_graph.h).
class PrimitiveDistribution {
 public:
  PrimitiveDistribution() = default;
  /// @throws InputError when probabilities are negative or not finite / do not sum to 1 (within
  ///         1e-6; they are renormalized), a type with positive probability has no Gaussian, a
  ///         Gaussian's type or dimensions are wrong, its mean is not a usable state (unit
  ///         quaternion / axis within 1e-6, positive sizes) or its covariance is not
  ///         finite, symmetric and positive semi-definite (within 1e-9 relative).
  /// The Gaussians are taken by value: pass them with std::move to avoid copying them (the
  /// covariance is symmetrized in place, 0.5 (C + C^T)). No other heap allocation.
  /// `reach`: the reach Gaussians (see the class comment), checked like `g`; a reach Gaussian
  /// needs a Gaussian of its type.
  PrimitiveDistribution(const std::array<double, kPrimitiveTypeCount>& type_probability,
                        std::array<std::optional<TypeGaussian>, kPrimitiveTypeCount> g,
                        std::array<std::optional<TypeGaussian>, kPrimitiveTypeCount> reach = {});

  /// True for a default-constructed distribution.
  bool empty() const { return p_[0] + p_[1] + p_[2] == 0.0; }
  double probability(PrimitiveType type) const { return p_[static_cast<int>(type)]; }
  const std::array<double, kPrimitiveTypeCount>& probabilities() const { return p_; }
  const std::optional<TypeGaussian>& gaussian(PrimitiveType type) const {
    return g_[static_cast<int>(type)];
  }
  /// The reach Gaussian of `type`, if it has one (see the class comment).
  const std::optional<TypeGaussian>& reachGaussian(PrimitiveType type) const {
    return reach_[static_cast<int>(type)];
  }
  /// True when some type has a reach Gaussian.
  bool hasReach() const { return reach_[0] || reach_[1] || reach_[2]; }
  /// The most probable type (ties: box < cylinder < sphere).
  /// @throws std::logic_error when empty.
  PrimitiveType mostLikelyType() const;
  /// The mean primitive of the most probable type. @throws std::logic_error when empty.
  Primitive mostLikely() const;
  /// The mean primitive of `type`. @throws std::logic_error when `type` has no Gaussian.
  Primitive mean(PrimitiveType type) const;
  /// Draws a type from P(type), then a state from its Gaussian (see sample(type, rng)).
  /// @throws std::logic_error when empty.
  Primitive sample(Rng& rng) const;
  /// With `reach` false: sample(rng). With `reach` true: draws a type, then one more uniform
  /// number u (always, so that every object takes the same number of draws), then a state from
  /// the type's reach Gaussian when it has one and u < kReachPrior, otherwise from its Gaussian.
  /// @throws std::logic_error when empty.
  Primitive sample(Rng& rng, bool reach) const;
  /// Draws a state of `type` from N(mean, covariance); the quaternion / axis is renormalized and
  /// sizes are kept positive (a negative draw is reflected, then clamped at kMinimumSampledSize).
  /// @throws std::logic_error when `type` has no Gaussian.
  Primitive sample(PrimitiveType type, Rng& rng) const;

  /// Smallest size (edge, radius, height) a sample takes, m.
  static constexpr double kMinimumSampledSize = 1e-3;
  /// Prior probability of a type's reach alternative: a face hidden up to a surface either
  /// reaches it or not, and the points say nothing either way.
  static constexpr double kReachPrior = 0.5;

 private:
  std::array<double, kPrimitiveTypeCount> p_{0.0, 0.0, 0.0};
  std::array<std::optional<TypeGaussian>, kPrimitiveTypeCount> g_;
  std::array<std::optional<TypeGaussian>, kPrimitiveTypeCount> reach_;
  // Square roots of the covariances (L with L L^T = covariance), cached for sampling; one per
  // type, of that type's fixed state dimension (no heap storage). Zero while a type has no
  // Gaussian.
  Eigen::Matrix<double, 10, 10> chol_box_ = Eigen::Matrix<double, 10, 10>::Zero();
  Eigen::Matrix<double, 8, 8> chol_cylinder_ = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 4, 4> chol_sphere_ = Eigen::Matrix<double, 4, 4>::Zero();
  // The same for the reach Gaussians (spheres have no hidden faces, so no reach).
  Eigen::Matrix<double, 10, 10> reach_chol_box_ = Eigen::Matrix<double, 10, 10>::Zero();
  Eigen::Matrix<double, 8, 8> reach_chol_cylinder_ = Eigen::Matrix<double, 8, 8>::Zero();

  Primitive drawFrom(PrimitiveType type, bool reach, Rng& rng) const;
  int drawType(Rng& rng) const;
};

}  // namespace cairn::perception
