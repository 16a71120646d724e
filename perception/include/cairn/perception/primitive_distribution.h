#pragma once
/// @file
/// The paper's per-object distribution over primitives: P(type) and, per type, a Gaussian
/// N(mean, covariance) over that type's state vector (see cairn/core/primitive.h).

#include <Eigen/Core>
#include <array>
#include <optional>

#include "cairn/core/primitive.h"
#include "cairn/core/random.h"

namespace cairn {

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
  PrimitiveDistribution(const std::array<double, kPrimitiveTypeCount>& type_probability,
                        std::array<std::optional<TypeGaussian>, kPrimitiveTypeCount> g);

  /// True for a default-constructed distribution.
  bool empty() const { return p_[0] + p_[1] + p_[2] == 0.0; }
  double probability(PrimitiveType type) const { return p_[static_cast<int>(type)]; }
  const std::array<double, kPrimitiveTypeCount>& probabilities() const { return p_; }
  const std::optional<TypeGaussian>& gaussian(PrimitiveType type) const {
    return g_[static_cast<int>(type)];
  }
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
  /// Draws a state of `type` from N(mean, covariance); the quaternion / axis is renormalized and
  /// sizes are kept positive (a negative draw is reflected, then clamped at kMinimumSampledSize).
  /// @throws std::logic_error when `type` has no Gaussian.
  Primitive sample(PrimitiveType type, Rng& rng) const;

  /// Smallest size (edge, radius, height) a sample takes, m.
  static constexpr double kMinimumSampledSize = 1e-3;

 private:
  std::array<double, kPrimitiveTypeCount> p_{0.0, 0.0, 0.0};
  std::array<std::optional<TypeGaussian>, kPrimitiveTypeCount> g_;
  // Square roots of the covariances (L with L L^T = covariance), cached for sampling; one per
  // type, of that type's fixed state dimension (no heap storage). Zero while a type has no
  // Gaussian.
  Eigen::Matrix<double, 10, 10> chol_box_ = Eigen::Matrix<double, 10, 10>::Zero();
  Eigen::Matrix<double, 8, 8> chol_cylinder_ = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 4, 4> chol_sphere_ = Eigen::Matrix<double, 4, 4>::Zero();
};

}  // namespace cairn
