#include "state_alignment.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

namespace cairn::perception::detail {
namespace {

Eigen::Quaterniond negated(const Eigen::Quaterniond& q) {
  return Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z());
}

// Edge lengths of a box whose frame was changed from R to R P.
Eigen::Vector3d permutedSize(const Eigen::Vector3d& size, const Eigen::Matrix3d& P) {
  return P.cwiseAbs().transpose() * size;
}

Box withFrame(const Box& box, const Eigen::Matrix3d& P) {
  Box out = box;
  out.R_CB = Eigen::Quaterniond(box.R_CB.toRotationMatrix() * P).normalized();
  out.size = permutedSize(box.size, P);
  return out;
}

}  // namespace

const std::array<Eigen::Matrix3d, 24>& axisPermutations() {
  static const std::array<Eigen::Matrix3d, 24> table = [] {
    std::array<Eigen::Matrix3d, 24> out;
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    int n = 0;
    for (const auto& perm : perms)
      for (int signs = 0; signs < 8; ++signs) {
        Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
        for (int j = 0; j < 3; ++j) P(perm[j], j) = (signs >> j) & 1 ? -1.0 : 1.0;
        if (P.determinant() > 0) out[n++] = P;
      }
    return out;
  }();
  return table;
}

Box alignBox(const Box& box, const Eigen::Quaterniond& R_ref) {
  const Eigen::Matrix3d R = box.R_CB.toRotationMatrix();
  const Eigen::Matrix3d Rt_ref = R_ref.toRotationMatrix().transpose();
  double best = -1e300;
  const Eigen::Matrix3d* best_P = nullptr;
  for (const Eigen::Matrix3d& P : axisPermutations()) {
    const double score = (Rt_ref * R * P).trace();  // 1 + 2 cos(angle)
    if (score > best) best = score, best_P = &P;
  }
  Box out = withFrame(box, *best_P);
  if (out.R_CB.coeffs().dot(R_ref.coeffs()) < 0.0) out.R_CB = negated(out.R_CB);
  return out;
}

Cylinder alignCylinder(const Cylinder& cylinder, const Eigen::Vector3d& axis_ref) {
  Cylinder out = cylinder;
  if (out.axis.dot(axis_ref) < 0.0) out.axis = -out.axis;
  return out;
}

Primitive alignTo(const Primitive& p, const Primitive& reference) {
  if (p.type() != reference.type()) throw std::logic_error("alignTo: different primitive types");
  if (const Box* b = p.box()) return alignBox(*b, reference.box()->R_CB);
  if (const Cylinder* c = p.cylinder()) return alignCylinder(*c, reference.cylinder()->axis);
  return p;
}

Primitive canonical(const Primitive& p, const Eigen::Vector3d& up) {
  if (const Box* b = p.box()) {
    const Eigen::Matrix3d R = b->R_CB.toRotationMatrix();
    double best = -1e300;
    const Eigen::Matrix3d* best_P = nullptr;
    for (const Eigen::Matrix3d& P : axisPermutations()) {
      const Eigen::Matrix3d RP = R * P;
      const double score = 4.0 * RP.col(2).dot(up) + RP(0, 0);
      if (score > best) best = score, best_P = &P;
    }
    Box out = withFrame(*b, *best_P);
    if (out.R_CB.w() < 0.0) out.R_CB = negated(out.R_CB);
    return out;
  }
  if (const Cylinder* c = p.cylinder()) {
    Cylinder out = *c;
    const double d = out.axis.dot(up);
    if (d < -1e-9 || (std::abs(d) <= 1e-9 && out.axis.x() < 0.0)) out.axis = -out.axis;
    return out;
  }
  return p;
}

Eigen::VectorXd varianceFloor(PrimitiveType type) {
  const double pos = 1e-6, quat = 2.5e-5, axis = 1e-4, size = 1e-6;
  Eigen::VectorXd f(stateDimension(type));
  switch (type) {
    case PrimitiveType::kBox:
      f << pos, pos, pos, quat, quat, quat, quat, size, size, size;
      break;
    case PrimitiveType::kCylinder:
      f << pos, pos, pos, axis, axis, axis, size, size;
      break;
    case PrimitiveType::kSphere:
      f << pos, pos, pos, size;
      break;
  }
  return f;
}

TypeGaussian weightedGaussian(PrimitiveType type, const std::vector<Hypothesis>& hypotheses,
                              const std::vector<double>& weights, const Eigen::Vector3d& up,
                              bool reach_surfaces) {
  if (hypotheses.empty() || hypotheses.size() != weights.size())
    throw std::logic_error("weightedGaussian: no hypotheses or mismatched weights");
  const int dim = stateDimension(type);
  const std::size_t n = hypotheses.size();
  double total = 0.0;
  std::size_t ref = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (hypotheses[j].type() != type)
      throw std::logic_error("weightedGaussian: hypothesis of another type");
    if (!(weights[j] >= 0.0)) throw std::logic_error("weightedGaussian: negative weight");
    total += weights[j];
    if (weights[j] > weights[ref]) ref = j;
  }
  if (!(total > 0.0)) throw std::logic_error("weightedGaussian: all weights are zero");
  std::vector<double> w(n);
  for (std::size_t j = 0; j < n; ++j) w[j] = weights[j] / total;

  Primitive reference = canonical(hypotheses[ref].primitive, up);
  std::vector<Eigen::VectorXd> x(n);
  std::vector<Eigen::MatrixXd> within(n);
  Eigen::VectorXd mean(dim);
  for (int pass = 0; pass < 2; ++pass) {
    mean.setZero();
    for (std::size_t j = 0; j < n; ++j) {
      const Primitive a = alignTo(hypotheses[j].primitive, reference);
      x[j] = a.state();
      within[j] = Eigen::MatrixXd::Zero(dim, dim);
      for (const HiddenExtent& e : hypotheses[j].hidden) {
        Eigen::VectorXd J = Eigen::VectorXd::Zero(dim);
        J.head<3>() = 0.5 * e.direction_C;
        if (const Box* b = a.box()) {
          int k;
          (b->R_CB.toRotationMatrix().transpose() * e.direction_C).cwiseAbs().maxCoeff(&k);
          J[7 + k] = 1.0;
        } else if (a.cylinder()) {
          J[7] = 1.0;
        } else {
          continue;
        }
        const double m = e.max_extension;
        if (e.contact || (reach_surfaces && e.surface)) {  // the face reaches the surface
          x[j] += J * m;
          continue;
        }
        x[j] += J * (0.5 * m);
        within[j] += J * J.transpose() * (m * m / 12.0);
      }
      mean += w[j] * x[j];
    }
    if (type == PrimitiveType::kBox) {
      mean.segment<4>(3).normalize();
    } else if (type == PrimitiveType::kCylinder) {
      mean.segment<3>(3).normalize();
    }
    reference = Primitive::fromState(type, mean);
  }
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(dim, dim);
  double w2 = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::VectorXd d = x[j] - mean;
    cov += w[j] * (within[j] + d * d.transpose());
    w2 += w[j] * w[j];
  }
  cov = 0.5 * (cov + cov.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  const Eigen::VectorXd lambda = eig.eigenvalues().cwiseMax(0.0);
  cov = eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
  cov = 0.5 * (cov + cov.transpose()).eval();
  cov.diagonal() += varianceFloor(type);

  TypeGaussian g;
  g.type = type;
  g.mean = mean;
  g.covariance = cov;
  g.hypotheses = static_cast<int>(n);
  g.effective_samples = 1.0 / w2;
  return g;
}

}  // namespace cairn::perception::detail
