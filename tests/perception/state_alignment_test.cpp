// Averaging states despite their symmetries: q ≡ -q, box axis permutations and sign flips,
// cylinder axis sign; hidden extents in the mixture moments; PSD covariances.
#include "state_alignment.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <set>

#include "cairn/core/random.h"

namespace cairn::perception::detail {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Box testBox() {
  Box b;
  b.center = Eigen::Vector3d(0.1, -0.05, 0.9);
  b.R_CB = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));
  b.size = Eigen::Vector3d(0.12, 0.08, 0.2);
  return b;
}

// The same solid: compares b to the truth re-expressed in b's frame.
void expectSameBox(const Box& b, const Box& truth, double tol_m, double tol_rad) {
  const Box t = alignBox(truth, b.R_CB);
  EXPECT_LT((b.center - t.center).norm(), tol_m);
  EXPECT_LT(b.R_CB.angularDistance(t.R_CB), tol_rad);
  EXPECT_LT((b.size - t.size).cwiseAbs().maxCoeff(), tol_m);
}

void expectSymmetricPsd(const Eigen::MatrixXd& m) {
  EXPECT_LT((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);  // regularized: positive definite
}

std::vector<Hypothesis> asHypotheses(const std::vector<Primitive>& ps) {
  std::vector<Hypothesis> out;
  for (const Primitive& p : ps) {
    Hypothesis h;
    h.primitive = p;
    out.push_back(h);
  }
  return out;
}

TEST(StateAlignment, TwentyFourDistinctAxisPermutations) {
  std::set<std::vector<int>> seen;
  for (const Eigen::Matrix3d& P : axisPermutations()) {
    EXPECT_NEAR(P.determinant(), 1.0, 1e-12);
    EXPECT_TRUE((P * P.transpose()).isIdentity(1e-12));
    std::vector<int> key;
    for (int i = 0; i < 9; ++i) key.push_back(static_cast<int>(P(i / 3, i % 3)));
    seen.insert(key);
  }
  EXPECT_EQ(seen.size(), 24u);
}

TEST(StateAlignment, EveryRepresentationOfABoxIsTheSameSolid) {
  const Box truth = testBox();
  const Primitive p(truth);
  for (const Eigen::Matrix3d& P : axisPermutations()) {
    Box b = truth;
    b.R_CB = Eigen::Quaterniond(truth.R_CB.toRotationMatrix() * P);
    b.size = P.cwiseAbs().transpose() * truth.size;
    // Same solid: the signed distance agrees everywhere.
    for (const Eigen::Vector3d& x :
         {Eigen::Vector3d(0.1, 0.0, 0.9), Eigen::Vector3d(0.2, -0.1, 1.0),
          Eigen::Vector3d(0.05, -0.02, 0.85)})
      EXPECT_NEAR(Primitive(b).signedDistance(x), p.signedDistance(x), 1e-12);
    // Aligning to the original recovers the original state (q up to sign: aligned hemisphere).
    const Box a = alignBox(b, truth.R_CB);
    EXPECT_LT((Primitive(a).state() - p.state()).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(StateAlignment, NegatedQuaternionsAverageToTheRotation) {
  const Box truth = testBox();
  Box neg = truth;
  neg.R_CB = Eigen::Quaterniond(-truth.R_CB.w(), -truth.R_CB.x(), -truth.R_CB.y(), -truth.R_CB.z());
  const TypeGaussian g = weightedGaussian(
      PrimitiveType::kBox, asHypotheses({Primitive(truth), Primitive(neg), Primitive(neg)}),
      {1.0, 1.0, 1.0}, Eigen::Vector3d(0, -1, 0));
  EXPECT_NEAR(g.mean.segment<4>(3).norm(), 1.0, 1e-12);
  expectSameBox(*Primitive::fromState(PrimitiveType::kBox, g.mean).box(), truth, 1e-9, 1e-9);
  // No spread beyond the regularization floor.
  EXPECT_LT((g.covariance - Eigen::MatrixXd(varianceFloor(PrimitiveType::kBox).asDiagonal()))
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  expectSymmetricPsd(g.covariance);
  EXPECT_NEAR(g.effective_samples, 3.0, 1e-12);
}

// Hypotheses scattered around the truth, each in a random representation, average to the truth.
TEST(StateAlignment, PermutedAndFlippedBoxesAverageToTheRightMean) {
  const Box truth = testBox();
  Rng rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 23);
  std::vector<Primitive> hyps;
  for (int i = 0; i < 200; ++i) {
    Box b = truth;
    const Eigen::Vector3d w(noise(rng), noise(rng), noise(rng));
    b.R_CB = Eigen::Quaterniond(Eigen::AngleAxisd(2 * kDeg * w.norm(), w.normalized())) * b.R_CB;
    b.center += 0.002 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    b.size += 0.002 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const Eigen::Matrix3d& P = axisPermutations()[pick(rng)];
    b.R_CB = Eigen::Quaterniond(b.R_CB.toRotationMatrix() * P);
    if (noise(rng) > 0) b.R_CB.coeffs() *= -1.0;
    b.size = P.cwiseAbs().transpose() * b.size;
    hyps.emplace_back(b);
  }
  const TypeGaussian g =
      weightedGaussian(PrimitiveType::kBox, asHypotheses(hyps),
                       std::vector<double>(hyps.size(), 1.0), Eigen::Vector3d(0, -1, 0));
  const Box mean = *Primitive::fromState(PrimitiveType::kBox, g.mean).box();
  expectSameBox(mean, truth, 0.001, 1.0 * kDeg);
  // The spread is that of the perturbations, not of the representations.
  for (int k = 7; k < 10; ++k) EXPECT_NEAR(std::sqrt(g.covariance(k, k)), 0.002, 0.0006);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::sqrt(g.covariance(k, k)), 0.002, 0.0006);
  expectSymmetricPsd(g.covariance);
  // Canonical form: the local z axis is the one closest to up.
  const Eigen::Matrix3d R = mean.R_CB.toRotationMatrix();
  const Eigen::Vector3d up(0, -1, 0);
  for (int k = 0; k < 2; ++k) EXPECT_GE(R.col(2).dot(up), R.col(k).dot(up) - 1e-12);
}

TEST(StateAlignment, FlippedCylinderAxesAverageToTheRightMean) {
  Cylinder truth;
  truth.center = Eigen::Vector3d(0.0, 0.1, 1.0);
  truth.axis = Eigen::Vector3d(0.2, -1.0, 0.1).normalized();
  truth.radius = 0.04;
  truth.height = 0.12;
  Rng rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<Primitive> hyps;
  for (int i = 0; i < 100; ++i) {
    Cylinder c = truth;
    c.axis = (truth.axis + 0.02 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng))).normalized();
    if (i % 2) c.axis = -c.axis;
    hyps.emplace_back(c);
  }
  const Eigen::Vector3d up(0, -1, 0);
  const TypeGaussian g = weightedGaussian(PrimitiveType::kCylinder, asHypotheses(hyps),
                                          std::vector<double>(hyps.size(), 1.0), up);
  const Cylinder mean = *Primitive::fromState(PrimitiveType::kCylinder, g.mean).cylinder();
  EXPECT_NEAR(g.mean.segment<3>(3).norm(), 1.0, 1e-12);
  EXPECT_GT(mean.axis.dot(truth.axis), std::cos(1.0 * kDeg));  // canonical: points up, as truth
  EXPECT_LT((mean.center - truth.center).norm(), 1e-12);
  EXPECT_NEAR(mean.radius, truth.radius, 1e-12);
  EXPECT_NEAR(mean.height, truth.height, 1e-12);
  // Axis spread ~0.02 per component, not ~1 (which flipped axes would give).
  for (int k = 3; k < 6; ++k) EXPECT_LT(std::sqrt(g.covariance(k, k)), 0.03);
  expectSymmetricPsd(g.covariance);
}

TEST(StateAlignment, HiddenExtentsEnterAsUniformSpread) {
  Box b = testBox();
  b.R_CB = Eigen::Quaterniond::Identity();
  Hypothesis h;
  h.primitive = b;
  h.hidden.push_back(HiddenExtent{Eigen::Vector3d(0, 0, 1), 0.06});  // face +z may grow 6 cm
  const TypeGaussian g =
      weightedGaussian(PrimitiveType::kBox, {h}, {1.0}, Eigen::Vector3d(0, -1, 0));
  const Box mean = *Primitive::fromState(PrimitiveType::kBox, g.mean).box();
  // Camera z is along one box axis; find it in the canonical mean.
  int kz;
  (mean.R_CB.toRotationMatrix().transpose() * Eigen::Vector3d::UnitZ()).cwiseAbs().maxCoeff(&kz);
  EXPECT_NEAR(mean.size[kz], 0.2 + 0.03, 1e-12);     // mean of U(0, 6 cm)
  EXPECT_NEAR(mean.center.z(), 0.9 + 0.015, 1e-12);  // the centre moves by half
  EXPECT_NEAR(g.covariance(7 + kz, 7 + kz), 0.06 * 0.06 / 12 + 1e-6, 1e-12);
  EXPECT_NEAR(g.covariance(2, 2), 0.06 * 0.06 / 48 + 1e-6, 1e-12);
  EXPECT_NEAR(g.covariance(2, 7 + kz), 0.06 * 0.06 / 24, 1e-12);  // centre and size correlated
}

TEST(StateAlignment, WeightsSelectTheHeavyHypothesis) {
  Sphere a, b;
  a.center = Eigen::Vector3d(0, 0, 1);
  a.radius = 0.05;
  b.center = Eigen::Vector3d(0.01, 0, 1);
  b.radius = 0.06;
  const TypeGaussian g =
      weightedGaussian(PrimitiveType::kSphere, asHypotheses({Primitive(a), Primitive(b)}),
                       {3.0, 1.0}, Eigen::Vector3d(0, -1, 0));
  EXPECT_NEAR(g.mean[0], 0.0025, 1e-12);
  EXPECT_NEAR(g.mean[3], 0.0525, 1e-12);
  EXPECT_NEAR(g.covariance(3, 3), 0.75 * 0.25 * 0.01 * 0.01 + 1e-6, 1e-12);
  EXPECT_NEAR(g.effective_samples, 1.0 / (0.75 * 0.75 + 0.25 * 0.25), 1e-12);
  EXPECT_THROW(weightedGaussian(PrimitiveType::kSphere, {}, {}, Eigen::Vector3d(0, -1, 0)),
               std::logic_error);
}

}  // namespace
}  // namespace cairn::perception::detail
