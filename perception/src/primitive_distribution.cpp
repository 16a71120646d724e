#include "cairn/perception/primitive_distribution.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cairn/core/error.h"

namespace cairn::perception {
namespace {

// The size components (kept positive) of a state vector are its last ones, from this index on.
int firstSizeIndex(PrimitiveType type) {
  return type == PrimitiveType::kBox ? 7 : type == PrimitiveType::kCylinder ? 6 : 3;
}

std::string typeName(int t) { return toString(static_cast<PrimitiveType>(t)); }

template <int N>
using Square = Eigen::Matrix<double, N, N>;

// The state dimension of each type at compile time (stateDimension(type) at run time).
template <int N>
constexpr bool isStateDimension() {
  return N == 10 || N == 8 || N == 4;
}

// A sufficient condition for the mean to pass both Primitive::fromState and the unit check:
// finite, quaternion / axis norm within 1e-6 of 1 (the same expression as the full check),
// positive sizes. Cheap (no allocation, no strings); when it does not hold, the full checks run
// and give their messages.
// The norm of a state's quaternion (box) or axis (cylinder), which must be 1; 1 for a sphere.
double unitPartNorm(PrimitiveType type, const Eigen::VectorXd& mean) {
  return type == PrimitiveType::kBox        ? mean.segment<4>(3).norm()
         : type == PrimitiveType::kCylinder ? mean.segment<3>(3).norm()
                                            : 1.0;
}

template <int N>
bool meanClearlyUsable(PrimitiveType type, const Eigen::VectorXd& mean) {
  const Eigen::Map<const Eigen::Matrix<double, N, 1>> m(mean.data());
  if (!m.allFinite()) return false;
  for (int i = firstSizeIndex(type); i < N; ++i)
    if (!(m[i] > 0.0)) return false;
  return std::abs(unitPartNorm(type, mean) - 1.0) <= 1e-6;
}

// Every loop of the factorization fully unrolled (N is fixed): the loop bookkeeping would
// otherwise be half of its instructions (measured: 10 x 10 in 98 instead of 212 ns). Unrolling
// changes no operation and no order.
#define CAIRN_UNROLL _Pragma("GCC unroll 16")

// The Cholesky factor L (L L^T = m, lower triangular) of a symmetric N x N matrix (N >= 8)
// in place; false when m is not numerically positive definite (a pivot <= 0). Eigen 3.4's
// unblocked LLT written out for fixed N, with the same operations in the same order, so the
// factor is bit-identical to Eigen::LLT's (which spends most of its time on the call overhead
// of one matrix-vector product per column at this size): pivot k is m(k, k) minus the
// sequential sum of row k's squares; column k below it loses, per row, the products with row k
// summed from 0 (Eigen's matrix-vector kernel; for the last row a dot product summed from its
// first term), then is divided by the pivot. The strict upper part is zeroed.
template <int N>
bool choleskyInPlace(Square<N>& m) {
  static_assert(N >= 8, "below 8 Eigen evaluates the products differently");
  CAIRN_UNROLL for (int k = 0; k < N; ++k) {
    double x = m(k, k);
    if (k > 0) {
      double s = m(k, 0) * m(k, 0);
      CAIRN_UNROLL for (int j = 1; j < k; ++j) s += m(k, j) * m(k, j);
      x -= s;
    }
    if (x <= 0.0) return false;
    m(k, k) = x = std::sqrt(x);
    if (k > 0) {
      if (k + 1 == N - 1) {
        double c = m(N - 1, 0) * m(k, 0);
        CAIRN_UNROLL for (int j = 1; j < k; ++j) c += m(N - 1, j) * m(k, j);
        m(N - 1, k) -= c;
      } else {
        CAIRN_UNROLL for (int i = k + 1; i < N; ++i) {
          double c = 0.0;
          CAIRN_UNROLL for (int j = 0; j < k; ++j) c += m(i, j) * m(k, j);
          m(i, k) -= c;
        }
      }
    }
    CAIRN_UNROLL for (int i = k + 1; i < N; ++i) m(i, k) /= x;
  }
  CAIRN_UNROLL for (int j = 1; j < N; ++j) {
    CAIRN_UNROLL for (int i = 0; i < j; ++i) m(i, j) = 0.0;
  }
  return true;
}
#undef CAIRN_UNROLL

// Checks the covariance of `gauss` (N = its state dimension, dimensions already checked),
// symmetrizes it in place and writes the sampling factor L (L L^T = covariance) into *factor.
// Fixed-size throughout: no heap temporaries. `fail(what)` throws.
template <int N, class Fail>
void checkAndFactor(TypeGaussian& gauss, Square<N>* factor, const Fail& fail) {
  static_assert(isStateDimension<N>());
  const PrimitiveType type = gauss.type;
  Eigen::Map<Square<N>> c(gauss.covariance.data());
  // Finite: a sum that is finite times 0 is 0 (a NaN or an infinity makes it NaN); a sum that
  // overflows is settled entry by entry. Tree reductions: cheaper than the entry-wise test.
  if (!(c.sum() * 0.0 == 0.0) && !c.allFinite()) fail("covariance is not finite");
  // The mean must be a usable primitive with a unit quaternion / axis (kept as given, so
  // that reading a written distribution reproduces it exactly).
  if (!meanClearlyUsable<N>(type, gauss.mean)) {
    try {
      Primitive::fromState(type, gauss.mean);
    } catch (const InputError& e) {
      fail(std::string("mean is not a usable state: ") + e.what());
    }
    if (!(std::abs(unitPartNorm(type, gauss.mean) - 1.0) <= 1e-6))
      fail("mean's quaternion / axis is not unit");
  }
  // Symmetric within 1e-9 of the largest magnitude, and 0.5 (C + C^T) in place (the same
  // arithmetic per entry as the expression; the diagonal too, 0.5 (c + c)), also the start of
  // the factor. Whole-matrix fixed-size expressions against one transposed copy: vectorized,
  // and their maxima are tree reductions (a loop over the pairs waits on one chain of maxima).
  const Square<N> t = c.transpose();
  const double scale = std::max(1e-300, c.cwiseAbs().maxCoeff());
  const double asymmetry = (c - t).cwiseAbs().maxCoeff();
  if (!(asymmetry <= 1e-9 * scale)) fail("covariance is not symmetric");
  *factor = 0.5 * (c + t);
  c = *factor;
  if (gauss.hypotheses < 0 || !std::isfinite(gauss.effective_samples) ||
      gauss.effective_samples < 0.0)
    fail("hypothesis counts are negative");
  // The sampling factor. A Cholesky factorization that succeeds proves the matrix positive
  // definite; only a merely semi-definite (or indefinite) one pays for the eigen
  // decomposition, which both checks it and gives the square root. Factorized in place in
  // *factor, with the same arithmetic in the same order as Eigen::LLT<Eigen::MatrixXd>: the
  // factor, and so every sampled scene, is bit-identical (box and cylinder: choleskyInPlace;
  // the sphere's 4 x 4: Eigen's fixed-size LLT, which Eigen evaluates like the dynamic one).
  if constexpr (N >= 8) {
    if (choleskyInPlace<N>(*factor)) return;
  } else {
    const Eigen::LLT<Eigen::Ref<Square<N>>> llt(*factor);
    if (llt.info() == Eigen::Success) {
      factor->template triangularView<Eigen::StrictlyUpper>().setZero();
      return;
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gauss.covariance);
  if (!(eig.eigenvalues().minCoeff() >= -1e-9 * scale))
    fail("covariance is not positive semi-definite");
  *factor = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

// Draws mean + L z with z ~ N(0, I) (N values from `rng`, in order), in the dynamic-size
// arithmetic of the product (Map: the same evaluation as on Eigen::MatrixXd).
template <int N>
Eigen::VectorXd drawState(const TypeGaussian& g, const Square<N>& factor, Rng& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix<double, N, 1> z;
  for (int i = 0; i < N; ++i) z[i] = normal(rng);
  return g.mean + Eigen::Map<const Eigen::MatrixXd>(factor.data(), N, N) *
                      Eigen::Map<const Eigen::VectorXd>(z.data(), N);
}

}  // namespace

PrimitiveDistribution::PrimitiveDistribution(
    const std::array<double, kPrimitiveTypeCount>& type_probability,
    std::array<std::optional<TypeGaussian>, kPrimitiveTypeCount> g,
    std::array<std::optional<TypeGaussian>, kPrimitiveTypeCount> reach)
    : p_(type_probability), g_(std::move(g)), reach_(std::move(reach)) {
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
    switch (type) {
      case PrimitiveType::kBox:
        checkAndFactor<10>(gauss, &chol_box_, fail);
        break;
      case PrimitiveType::kCylinder:
        checkAndFactor<8>(gauss, &chol_cylinder_, fail);
        break;
      case PrimitiveType::kSphere:
        checkAndFactor<4>(gauss, &chol_sphere_, fail);
        break;
    }
  }
  for (int t = 0; t < kPrimitiveTypeCount; ++t) {
    if (!reach_[t]) continue;
    const PrimitiveType type = static_cast<PrimitiveType>(t);
    auto fail = [&](const std::string& what) {
      throw InputError("the " + typeName(t) + " reach " + what);
    };
    if (!g_[t]) fail("Gaussian has no Gaussian of its type");
    TypeGaussian& gauss = *reach_[t];
    if (gauss.type != type) fail("Gaussian has another type");
    const int n = stateDimension(type);
    if (gauss.mean.size() != n || gauss.covariance.rows() != n || gauss.covariance.cols() != n)
      fail("Gaussian's mean / covariance do not have " + std::to_string(n) + " dimensions");
    switch (type) {
      case PrimitiveType::kBox:
        checkAndFactor<10>(gauss, &reach_chol_box_, fail);
        break;
      case PrimitiveType::kCylinder:
        checkAndFactor<8>(gauss, &reach_chol_cylinder_, fail);
        break;
      case PrimitiveType::kSphere:
        fail("Gaussian is not allowed (spheres have no hidden faces)");
    }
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

int PrimitiveDistribution::drawType(Rng& rng) const {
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
  return type;
}

Primitive PrimitiveDistribution::sample(Rng& rng) const {
  const int type = drawType(rng);
  return drawFrom(static_cast<PrimitiveType>(type), false, rng);
}

Primitive PrimitiveDistribution::sample(Rng& rng, bool reach) const {
  if (!reach) return sample(rng);
  const int type = drawType(rng);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const bool use_reach = uniform(rng) < kReachPrior && reach_[type].has_value();
  return drawFrom(static_cast<PrimitiveType>(type), use_reach, rng);
}

Primitive PrimitiveDistribution::sample(PrimitiveType type, Rng& rng) const {
  return drawFrom(type, false, rng);
}

Primitive PrimitiveDistribution::drawFrom(PrimitiveType type, bool reach, Rng& rng) const {
  const int t = static_cast<int>(type);
  const auto& g = reach ? reach_[t] : g_[t];
  if (!g)
    throw std::logic_error(std::string("PrimitiveDistribution::sample: no ") + toString(type) +
                           " Gaussian");
  Eigen::VectorXd x =
      type == PrimitiveType::kBox
          ? drawState<10>(*g, reach ? reach_chol_box_ : chol_box_, rng)
      : type == PrimitiveType::kCylinder
          ? drawState<8>(*g, reach ? reach_chol_cylinder_ : chol_cylinder_, rng)
          : drawState<4>(*g, chol_sphere_, rng);
  for (Eigen::Index i = firstSizeIndex(type); i < x.size(); ++i)
    x[i] = std::max(std::abs(x[i]), kMinimumSampledSize);
  // A rotation / axis drawn (improbably) at the origin: fall back to the mean's.
  if (type == PrimitiveType::kBox && x.segment<4>(3).norm() < 1e-9)
    x.segment<4>(3) = g->mean.segment<4>(3);
  if (type == PrimitiveType::kCylinder && x.segment<3>(3).norm() < 1e-9)
    x.segment<3>(3) = g->mean.segment<3>(3);
  return Primitive::fromState(type, x);
}

}  // namespace cairn::perception
