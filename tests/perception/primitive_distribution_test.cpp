// PrimitiveDistribution: validation, sampling statistics, reproducibility, positive sizes.
#include "cairn/perception/primitive_distribution.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstring>

#include "cairn/core/error.h"

namespace cairn::perception {
namespace {

TypeGaussian boxGaussian() {
  TypeGaussian g;
  g.type = PrimitiveType::kBox;
  g.mean.resize(10);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0, 1, 0)));
  g.mean << 0.1, -0.05, 0.9, q.w(), q.x(), q.y(), q.z(), 0.12, 0.08, 0.2;
  Eigen::VectorXd sd(10);
  sd << 0.01, 0.005, 0.008, 0.004, 0.004, 0.004, 0.004, 0.004, 0.003, 0.02;
  // A correlated covariance: centre z with the last edge (a hidden extent).
  Eigen::MatrixXd c = sd.cwiseProduct(sd).asDiagonal();
  c(2, 9) = c(9, 2) = 0.7 * sd[2] * sd[9];
  g.covariance = c;
  g.hypotheses = 50;
  g.effective_samples = 12.5;
  return g;
}

TypeGaussian sphereGaussian() {
  TypeGaussian g;
  g.type = PrimitiveType::kSphere;
  g.mean = Eigen::Vector4d(0.0, 0.1, 1.0, 0.05);
  g.covariance = Eigen::Vector4d(1e-5, 1e-5, 1e-5, 1e-6).asDiagonal();
  g.hypotheses = 10;
  g.effective_samples = 4.0;
  return g;
}

PrimitiveDistribution mixed() {
  return PrimitiveDistribution({0.7, 0.0, 0.3}, {boxGaussian(), std::nullopt, sphereGaussian()});
}

TEST(PrimitiveDistribution, Validation) {
  EXPECT_TRUE(PrimitiveDistribution().empty());
  Rng rng(1);
  EXPECT_THROW(PrimitiveDistribution().sample(rng), std::logic_error);
  EXPECT_NO_THROW(mixed());
  EXPECT_THROW(
      PrimitiveDistribution({0.7, 0.0, 0.4}, {boxGaussian(), std::nullopt, sphereGaussian()}),
      InputError);  // sum 1.1
  EXPECT_THROW(PrimitiveDistribution({0.7, 0.3, 0.0}, {boxGaussian(), std::nullopt, std::nullopt}),
               InputError);  // P(cylinder) > 0 without a Gaussian
  EXPECT_THROW(
      PrimitiveDistribution({1.0, 0.0, 0.0}, {sphereGaussian(), std::nullopt, std::nullopt}),
      InputError);  // wrong type in the slot
  TypeGaussian bad = boxGaussian();
  bad.covariance(0, 0) = -1.0;
  EXPECT_THROW(PrimitiveDistribution({1.0, 0.0, 0.0}, {bad, std::nullopt, std::nullopt}),
               InputError);  // not PSD
  bad = boxGaussian();
  bad.covariance(0, 1) = 1e-3;
  EXPECT_THROW(PrimitiveDistribution({1.0, 0.0, 0.0}, {bad, std::nullopt, std::nullopt}),
               InputError);  // not symmetric
  bad = boxGaussian();
  bad.mean[8] = -0.1;
  EXPECT_THROW(PrimitiveDistribution({1.0, 0.0, 0.0}, {bad, std::nullopt, std::nullopt}),
               InputError);  // negative size
  bad = boxGaussian();
  bad.mean.resize(8);
  EXPECT_THROW(PrimitiveDistribution({1.0, 0.0, 0.0}, {bad, std::nullopt, std::nullopt}),
               InputError);
  // Indefinite although every diagonal entry and 2 x 2 minor is fine (eigenvalue -0.2e-4 of
  // the position block): the Cholesky factorization fails and the eigen check rejects it.
  bad = boxGaussian();
  bad.covariance.topLeftCorner<3, 3>() << 1, -0.6, -0.6, -0.6, 1, -0.6, -0.6, -0.6, 1;
  bad.covariance.topLeftCorner<3, 3>() *= 1e-4;
  EXPECT_THROW(PrimitiveDistribution({1.0, 0.0, 0.0}, {bad, std::nullopt, std::nullopt}),
               InputError);
}

TEST(PrimitiveDistribution, SemiDefiniteCovarianceSamplesInItsRangeOnly) {
  // Rank one (no Cholesky factor): accepted, and samples vary along v alone.
  TypeGaussian g = sphereGaussian();
  const Eigen::Vector4d v(0.6, 0.0, 0.8, 0.0);
  g.covariance = 1e-4 * v * v.transpose();
  const PrimitiveDistribution d({0.0, 0.0, 1.0}, {std::nullopt, std::nullopt, g});
  Rng rng(4);
  double spread = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::VectorXd x = d.sample(PrimitiveType::kSphere, rng).state();
    const Eigen::Vector4d dx = x - g.mean;
    EXPECT_LT((dx - dx.dot(v) * v).norm(), 1e-9);
    spread += dx.dot(v) * dx.dot(v);
  }
  EXPECT_NEAR(std::sqrt(spread / 200), 1e-2, 2e-3);  // the standard deviation along v
}

TEST(PrimitiveDistribution, MostLikelyAndMean) {
  const PrimitiveDistribution d = mixed();
  EXPECT_EQ(d.mostLikelyType(), PrimitiveType::kBox);
  EXPECT_LT((d.mostLikely().state() - boxGaussian().mean).norm(), 1e-12);
  EXPECT_THROW(d.mean(PrimitiveType::kCylinder), std::logic_error);
}

TEST(PrimitiveDistribution, SamplingReproducesTypeProbabilitiesMeanAndCovariance) {
  const PrimitiveDistribution d = mixed();
  Rng rng(11);
  const int n = 40000;
  int boxes = 0;
  std::vector<Eigen::VectorXd> states;
  for (int i = 0; i < n; ++i) {
    const Primitive p = d.sample(rng);
    ASSERT_TRUE(p.problem().empty()) << p.problem();
    if (p.type() == PrimitiveType::kBox) {
      ++boxes;
      states.push_back(p.state());
    }
  }
  // P(box) = 0.7: binomial standard deviation ~0.0023.
  EXPECT_NEAR(static_cast<double>(boxes) / n, 0.7, 0.01);
  const TypeGaussian g = boxGaussian();
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(10);
  for (const Eigen::VectorXd& s : states) mean += s;
  mean /= static_cast<double>(states.size());
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(10, 10);
  for (const Eigen::VectorXd& s : states) cov += (s - mean) * (s - mean).transpose();
  cov /= static_cast<double>(states.size() - 1);
  const double m = static_cast<double>(states.size());
  for (int k = 0; k < 10; ++k) {
    const double sd = std::sqrt(g.covariance(k, k));
    if (k >= 3 && k < 7) continue;  // the quaternion is renormalized, checked below
    EXPECT_NEAR(mean[k], g.mean[k], 5.0 * sd / std::sqrt(m)) << "component " << k;
    EXPECT_NEAR(std::sqrt(cov(k, k)), sd, 0.03 * sd) << "component " << k;
  }
  // Correlation of centre z and the third edge.
  EXPECT_NEAR(cov(2, 9) / std::sqrt(cov(2, 2) * cov(9, 9)), 0.7, 0.02);
  // Renormalized quaternion: the mean direction is the Gaussian's mean; components orthogonal
  // to the mean quaternion (x and z here) keep their spread, the radial one is removed.
  EXPECT_LT((mean.segment<4>(3).normalized() - g.mean.segment<4>(3)).norm(), 0.001);
  for (int k : {4, 6})
    EXPECT_NEAR(std::sqrt(cov(k, k)), 0.004, 0.0003) << "quaternion component " << k;
}

TEST(PrimitiveDistribution, SamplingIsReproducibleWithASeed) {
  const PrimitiveDistribution d = mixed();
  Rng a(99), b(99), c(100);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const Primitive pa = d.sample(a), pb = d.sample(b), pc = d.sample(c);
    ASSERT_EQ(pa.type(), pb.type());
    ASSERT_EQ(pa.state(), pb.state());
    differs = differs || pa.type() != pc.type() || pa.state() != pc.state();
  }
  EXPECT_TRUE(differs);
}

TEST(PrimitiveDistribution, SampledSizesStayPositive) {
  TypeGaussian g = sphereGaussian();
  g.covariance(3, 3) = 0.05 * 0.05;  // radius 5 cm +- 5 cm
  const PrimitiveDistribution d({0.0, 0.0, 1.0}, {std::nullopt, std::nullopt, g});
  Rng rng(4);
  for (int i = 0; i < 5000; ++i) {
    const Primitive p = d.sample(rng);
    ASSERT_GE(p.sphere()->radius, PrimitiveDistribution::kMinimumSampledSize);
  }
}

// The sampling factor (fixed-size, partly written out) is bit-identical to the Cholesky factor
// of Eigen::LLT<Eigen::MatrixXd>: every draw equals mean + L z computed that way, z being the
// same normal draws. Random dense covariances of each type, some with exact zeros (their signs
// are where summation orders would show).
TEST(PrimitiveDistribution, SamplesMatchTheDynamicSizeCholeskyFactorBitForBit) {
  Rng setup(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_int_distribution<int> digit(0, 9);
  const Eigen::VectorXd means[] = {boxGaussian().mean,
                                   (Eigen::VectorXd(8) << 0, 0.1, 1, 0, 0, 1, 0.04, 0.1).finished(),
                                   sphereGaussian().mean};
  for (int trial = 0; trial < 300; ++trial) {
    const PrimitiveType type = static_cast<PrimitiveType>(trial % 3);
    const int n = stateDimension(type);
    Eigen::MatrixXd a(n, n);
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      a.data()[i] = 1e-3 * normal(setup);
      if (trial % 2 == 0 && digit(setup) < 3) a.data()[i] = digit(setup) < 5 ? 0.0 : -0.0;
    }
    TypeGaussian g;
    g.type = type;
    g.mean = means[trial % 3];
    const Eigen::MatrixXd c = a * a.transpose() + 1e-8 * Eigen::MatrixXd::Identity(n, n);
    g.covariance = 0.5 * (c + c.transpose());  // exactly symmetric: kept as it is
    std::array<std::optional<TypeGaussian>, kPrimitiveTypeCount> gaussians;
    gaussians[trial % 3] = g;
    std::array<double, kPrimitiveTypeCount> p{0.0, 0.0, 0.0};
    p[trial % 3] = 1.0;
    const PrimitiveDistribution d(p, gaussians);
    const Eigen::LLT<Eigen::MatrixXd> llt(g.covariance);
    ASSERT_EQ(llt.info(), Eigen::Success);
    const Eigen::MatrixXd L = llt.matrixL();
    Rng rng(trial), replay(trial);
    for (int k = 0; k < 5; ++k) {
      const Primitive sampled = d.sample(type, rng);
      std::normal_distribution<double> z_normal(0.0, 1.0);
      Eigen::VectorXd z(n);
      for (int i = 0; i < n; ++i) z[i] = z_normal(replay);
      Eigen::VectorXd x = g.mean + L * z;
      const int first_size = type == PrimitiveType::kBox        ? 7
                             : type == PrimitiveType::kCylinder ? 6
                                                                : 3;
      for (int i = first_size; i < n; ++i)
        x[i] = std::max(std::abs(x[i]), PrimitiveDistribution::kMinimumSampledSize);
      const Eigen::VectorXd expected = Primitive::fromState(type, x).state();
      const Eigen::VectorXd got = sampled.state();
      ASSERT_EQ(got.size(), expected.size());
      ASSERT_EQ(std::memcmp(got.data(), expected.data(), sizeof(double) * n), 0)
          << "trial " << trial << " (" << toString(type) << "), draw " << k;
    }
  }
}

}  // namespace
}  // namespace cairn::perception
