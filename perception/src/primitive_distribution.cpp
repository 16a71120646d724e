#include "cairn/perception/primitive_distribution.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cairn/core/error.h"

namespace cairn {
namespace {

// Indices of the size components (kept positive) of a state vector.
std::vector<int> sizeIndices(PrimitiveType type) {
  switch (type) {
    case PrimitiveType::kBox:
      return {7, 8, 9};
    case PrimitiveType::kCylinder:
      return {6, 7};
    case PrimitiveType::kSphere:
      return {3};
  }
  return {};
}

std::string typeName(int t) { return toString(static_cast<PrimitiveType>(t)); }

}  // namespace

PrimitiveDistribution::PrimitiveDistribution(
    const std::array<double, kPrimitiveTypeCount>& type_probability,
    const std::array<std::optional<TypeGaussian>, kPrimitiveTypeCount>& g)
    : p_(type_probability), g_(g) {
  // Error messages are built only on failure: received graphs construct many distributions.
  double sum = 0.0;
  for (int t = 0; t < kPrimitiveTypeCount; ++t) {
    if (!(std::isfinite(p_[t]) && p_[t] >= 0.0))
      throw InputError("P(" + typeName(t) + ") is negative or not finite");
    sum += p_[t];
  }
  if (!(std::abs(sum - 1.0) <= 1e-6)) {
    std::ostringstream m;
    m << "type probabilities sum to " << sum << ", not 1";
    throw InputError(m.str());
  }
  if (sum != 1.0)
    for (double& p : p_) p /= sum;
  for (int t = 0; t < kPrimitiveTypeCount; ++t) {
    const PrimitiveType type = static_cast<PrimitiveType>(t);
    auto fail = [&](const std::string& what) {
      throw InputError("the " + typeName(t) + " " + what);
    };
    if (!g_[t]) {
      if (p_[t] != 0.0)
        throw InputError("P(" + typeName(t) + ") > 0 but no " + typeName(t) + " Gaussian");
      continue;
    }
    TypeGaussian& gauss = *g_[t];
    if (gauss.type != type) fail("Gaussian has another type");
    const int n = stateDimension(type);
    if (gauss.mean.size() != n) {
      fail("mean has " + std::to_string(gauss.mean.size()) + " values, expected " +
           std::to_string(n));
    }
    if (gauss.covariance.rows() != n || gauss.covariance.cols() != n)
      fail("covariance is not " + std::to_string(n) + " x " + std::to_string(n));
    if (!gauss.covariance.allFinite()) fail("covariance is not finite");
    // The mean must be a usable primitive with a unit quaternion / axis (kept as given, so
    // that reading a written distribution reproduces it exactly).
    try {
      Primitive::fromState(type, gauss.mean);
    } catch (const InputError& e) {
      fail(std::string("mean is not a usable state: ") + e.what());
    }
    const double unit = type == PrimitiveType::kBox        ? gauss.mean.segment<4>(3).norm()
                        : type == PrimitiveType::kCylinder ? gauss.mean.segment<3>(3).norm()
                                                           : 1.0;
    if (!(std::abs(unit - 1.0) <= 1e-6)) fail("mean's quaternion / axis is not unit");
    const double scale = std::max(1e-300, gauss.covariance.cwiseAbs().maxCoeff());
    if (!((gauss.covariance - gauss.covariance.transpose()).cwiseAbs().maxCoeff() <=
          1e-9 * scale))
      fail("covariance is not symmetric");
    gauss.covariance = 0.5 * (gauss.covariance + gauss.covariance.transpose()).eval();
    if (gauss.hypotheses < 0 || !std::isfinite(gauss.effective_samples) ||
        gauss.effective_samples < 0.0)
      fail("hypothesis counts are negative");
    // The sampling factor L (L L^T = covariance). A Cholesky factorization that succeeds proves
    // the matrix positive definite; only a merely semi-definite (or indefinite) one pays for the
    // eigen decomposition, which both checks it and gives the square root.
    Eigen::LLT<Eigen::MatrixXd> llt(gauss.covariance);
    if (llt.info() == Eigen::Success) {
      chol_[t] = llt.matrixL();
      continue;
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gauss.covariance);
    if (!(eig.eigenvalues().minCoeff() >= -1e-9 * scale))
      fail("covariance is not positive semi-definite");
    chol_[t] = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  }
}

PrimitiveType PrimitiveDistribution::mostLikelyType() const {
  if (empty()) throw std::logic_error("PrimitiveDistribution::mostLikelyType: empty distribution");
  int best = 0;
  for (int t = 1; t < kPrimitiveTypeCount; ++t)
    if (p_[t] > p_[best]) best = t;
  return static_cast<PrimitiveType>(best);
}

Primitive PrimitiveDistribution::mostLikely() const { return mean(mostLikelyType()); }

Primitive PrimitiveDistribution::mean(PrimitiveType type) const {
  const auto& g = g_[static_cast<int>(type)];
  if (!g)
    throw std::logic_error(std::string("PrimitiveDistribution::mean: no ") + toString(type) +
                           " Gaussian");
  return Primitive::fromState(type, g->mean);
}

Primitive PrimitiveDistribution::sample(Rng& rng) const {
  if (empty()) throw std::logic_error("PrimitiveDistribution::sample: empty distribution");
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double u = uniform(rng);
  double acc = 0.0;
  int type = kPrimitiveTypeCount - 1;
  for (int t = 0; t < kPrimitiveTypeCount; ++t) {
    acc += p_[t];
    if (u < acc && p_[t] > 0.0) {
      type = t;
      break;
    }
  }
  while (p_[type] == 0.0 && type > 0) --type;  // round-off at the top end
  return sample(static_cast<PrimitiveType>(type), rng);
}

Primitive PrimitiveDistribution::sample(PrimitiveType type, Rng& rng) const {
  const int t = static_cast<int>(type);
  const auto& g = g_[t];
  if (!g)
    throw std::logic_error(std::string("PrimitiveDistribution::sample: no ") + toString(type) +
                           " Gaussian");
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = static_cast<int>(g->mean.size());
  Eigen::VectorXd z(n);
  for (int i = 0; i < n; ++i) z[i] = normal(rng);
  Eigen::VectorXd x = g->mean + chol_[t] * z;
  for (int i : sizeIndices(type)) x[i] = std::max(std::abs(x[i]), kMinimumSampledSize);
  // A rotation / axis drawn (improbably) at the origin: fall back to the mean's.
  if (type == PrimitiveType::kBox && x.segment<4>(3).norm() < 1e-9)
    x.segment<4>(3) = g->mean.segment<4>(3);
  if (type == PrimitiveType::kCylinder && x.segment<3>(3).norm() < 1e-9)
    x.segment<3>(3) = g->mean.segment<3>(3);
  return Primitive::fromState(type, x);
}

}  // namespace cairn
