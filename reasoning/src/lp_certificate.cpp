#include "lp_certificate.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace cairn::reasoning::detail {
namespace {

// The LU of a 6 x 6 basis (one object: most LPs) and its solves, with the arithmetic of
// Eigen's PartialPivLU and triangular solves on dynamic-size matrices operation for operation
// (the same pivots, products, differences and quotients in the same order, hence the same
// roundings), without their dynamic-size overhead: Eigen's unblocked LU (sizes <= 16), the
// column-major solves (axpy updates, skipped for a zero entry) and the row-major solves of the
// transposes (dot products summed as Eigen's SSE2 reduction adds them: pairs of two-lane
// partial sums, then the rest in order).
struct Lu6 {
  static constexpr int kN = 6;
  double a[kN * kN];  // column-major L\U
  int perm[kN];       // Eigen's permutationP().indices()

  double& at(int i, int j) { return a[i + kN * j]; }
  double at(int i, int j) const { return a[i + kN * j]; }

  void compute(const Eigen::MatrixXd& m) {
    for (int e = 0; e < kN * kN; ++e) a[e] = m.data()[e];
    int transposition[kN];
    for (int k = 0; k < kN; ++k) {
      int best = k;
      double biggest = std::abs(at(k, k));
      for (int i = k + 1; i < kN; ++i) {
        const double v = std::abs(at(i, k));
        if (v > biggest) {
          biggest = v;
          best = i;
        }
      }
      transposition[k] = best;
      if (biggest != 0.0) {
        if (best != k) {
          for (int j = 0; j < kN; ++j) std::swap(at(k, j), at(best, j));
        }
        const double pivot = at(k, k);
        for (int i = k + 1; i < kN; ++i) at(i, k) /= pivot;
      }
      for (int j = k + 1; j < kN; ++j) {
        const double u = at(k, j);
        for (int i = k + 1; i < kN; ++i) at(i, j) -= u * at(i, k);
      }
    }
    for (int i = 0; i < kN; ++i) perm[i] = i;
    for (int k = kN - 1; k >= 0; --k) std::swap(perm[k], perm[transposition[k]]);
  }

  // sum of t[0..n) as Eigen's LinearVectorizedTraversal redux with two-lane packets (n <= 5).
  static double sum(const double* t, int n) {
    if (n < 2) return t[0];
    double res;
    int done;
    if (n >= 4) {
      res = (t[0] + t[2]) + (t[1] + t[3]);
      done = 4;
    } else {
      res = t[0] + t[1];
      done = 2;
    }
    for (int i = done; i < n; ++i) res = res + t[i];
    return res;
  }

  // B x = rhs (as luSolve below).
  void solve(const Eigen::VectorXd& rhs, Eigen::VectorXd* dst) const {
    dst->resize(kN);
    double* d = dst->data();
    for (int i = 0; i < kN; ++i) d[perm[i]] = rhs[i];
    for (int i = 0; i < kN; ++i) {  // unit lower
      if (d[i] != 0.0) {
        const double x = d[i];
        for (int j = i + 1; j < kN; ++j) d[j] -= x * at(j, i);
      }
    }
    for (int i = kN - 1; i >= 0; --i) {  // upper
      if (d[i] != 0.0) {
        d[i] /= at(i, i);
        const double x = d[i];
        for (int j = 0; j < i; ++j) d[j] -= x * at(j, i);
      }
    }
  }

  // B^T x = rhs (as luSolveTransposed below).
  void solveTransposed(const Eigen::VectorXd& rhs, Eigen::VectorXd* dst) const {
    double c[kN], t[kN];
    for (int i = 0; i < kN; ++i) c[i] = rhs[i];
    for (int i = 0; i < kN; ++i) {  // U^T: lower, row by row
      if (i > 0) {
        for (int j = 0; j < i; ++j) t[j] = at(j, i) * c[j];
        c[i] -= sum(t, i);
      }
      if (c[i] != 0.0) c[i] /= at(i, i);
    }
    for (int i = kN - 1; i >= 0; --i) {  // L^T: unit upper, row by row from the last
      const int n = kN - 1 - i;
      if (n > 0) {
        for (int j = 0; j < n; ++j) t[j] = at(i + 1 + j, i) * c[i + 1 + j];
        c[i] -= sum(t, n);
      }
    }
    dst->resize(kN);
    for (int i = 0; i < kN; ++i) (*dst)[i] = c[perm[i]];
  }
};

// Work space (per thread and number of rows): the basis matrix, its factorization and the
// vectors keep their storage, so a try allocates nothing once its size has been seen.
struct CertificateScratch {
  Eigen::MatrixXd basis;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;  // rows != 6
  Lu6 lu6;                                   // rows == 6
  bool small = false;
  Eigen::VectorXd b, x, cost, basic_force, y, w, permuted;
  std::vector<char> is_basic;
};

// B x = rhs and B^T x = rhs by the steps of Eigen's PartialPivLU::solve and its transpose (the
// same triangular solves, so the same rounding) with the row permutation applied by index: a
// permutation product would be evaluated into a temporary (an allocation per solve); moving
// the entries is exact either way.
void luSolve(const CertificateScratch& s, const Eigen::VectorXd& rhs, Eigen::VectorXd* dst) {
  if (s.small) {
    s.lu6.solve(rhs, dst);
    return;
  }
  const auto& p = s.lu.permutationP().indices();  // (P v)[p_i] = v_i
  dst->resize(rhs.size());
  for (Eigen::Index i = 0; i < rhs.size(); ++i) (*dst)[p[i]] = rhs[i];
  s.lu.matrixLU().triangularView<Eigen::UnitLower>().solveInPlace(*dst);
  s.lu.matrixLU().triangularView<Eigen::Upper>().solveInPlace(*dst);
}

void luSolveTransposed(CertificateScratch* s, const Eigen::VectorXd& rhs, Eigen::VectorXd* dst) {
  if (s->small) {
    s->lu6.solveTransposed(rhs, dst);
    return;
  }
  Eigen::VectorXd& c = s->permuted;
  c = rhs;
  s->lu.matrixLU().triangularView<Eigen::Upper>().transpose().solveInPlace(c);
  s->lu.matrixLU().triangularView<Eigen::UnitLower>().transpose().solveInPlace(c);
  const auto& p = s->lu.permutationP().indices();  // (P^T v)_i = v[p_i]
  dst->resize(rhs.size());
  for (Eigen::Index i = 0; i < rhs.size(); ++i) (*dst)[i] = c[p[i]];
}

[[gnu::noinline]] CertificateScratch& certificateScratch(int rows) {
  thread_local std::vector<std::unique_ptr<CertificateScratch>> by_rows;
  const size_t k = static_cast<size_t>(rows);
  if (k >= by_rows.size()) by_rows.resize(k + 1);
  if (!by_rows[k]) by_rows[k] = std::make_unique<CertificateScratch>();
  return *by_rows[k];
}

// Margins of the checks. The computed dot products have at most 12 terms of size <= ~10, so
// their rounding error is below 1e-13; the checks use margins well above it.
constexpr double kDualShift = 1e-9;    // y' = y − shift·w makes basic force columns strict
constexpr double kUnique = 1e-9;       // reduced cost of non-basic columns (relative)
constexpr double kPrimalFeasible = 1e-9;  // basic values >= −this, basic logicals within it
constexpr double kStrictDual = 1e-12;  // a_j^T y' must be <= −this (relative to the sizes)
// CLP reaches its optimum within its primal / dual tolerances (1e-7 per row): a bound this far
// beyond the threshold decides the same way as CLP's solution.
constexpr double kClpSlack = 1e-5;

// Whether the basis with basic values s->x and dual s->y is the unique optimum: its basic
// solution is feasible and every non-basic column has a strictly positive reduced cost.
bool uniqueOptimum(const ComponentLp& lp, const std::vector<int>& basis, CertificateScratch* sp) {
  CertificateScratch& s = *sp;
  const int R = lp.rows;
  // Primal feasible: basic values >= 0, basic row logicals 0.
  for (int k = 0; k < R; ++k) {
    const int col = basis[k];
    const double v = s.x[k];
    if (col >= lp.cols ? !(std::abs(v) <= kPrimalFeasible) : !(v >= -kPrimalFeasible)) {
      return false;
    }
  }
  // Dual y (B^T y = c_B). Strictly positive reduced costs of all non-basic columns make
  // the optimum unique (every optimal solution has them at 0, so it is the basic solution).
  s.is_basic.assign(lp.cols, 0);
  for (int col : basis) {
    if (col < lp.cols) s.is_basic[col] = 1;
  }
  for (int col = 0; col < lp.force_columns; ++col) {
    if (s.is_basic[col]) continue;
    double dot = 0.0, size = 0.0;
    for (CoinBigIndex e = lp.start[col]; e < lp.start[col + 1]; ++e) {
      const double term = lp.value[e] * s.y[lp.index[e]];
      dot += term;
      size += std::abs(term);
    }
    if (!(dot <= -kUnique * (1.0 + size))) return false;
  }
  for (int r = 0; r < R; ++r) {
    const int plus = lp.force_columns + 2 * r;
    if (!s.is_basic[plus] && !(s.y[r] <= 1.0 - kUnique)) return false;
    if (!s.is_basic[plus + 1] && !(s.y[r] >= -1.0 + kUnique)) return false;
  }
  return true;
}

}  // namespace

void certifyFromBasis(const ComponentLp& lp, const std::vector<int>& basis, double tolerance,
                      LpCertificate* out) {
  out->verdict = LpVerdict::kUndecided;
  const int R = lp.rows;
  if (R <= 0 || static_cast<int>(basis.size()) != R) return;
  CertificateScratch& s = certificateScratch(R);
  s.basis.setZero(R, R);
  s.cost.setZero(R);
  s.basic_force.setZero(R);
  for (int k = 0; k < R; ++k) {
    const int col = basis[k];
    if (col < 0 || col >= lp.cols + R) return;
    if (col >= lp.cols) {
      s.basis(col - lp.cols, k) = 1.0;  // row logical (fixed at 0)
      continue;
    }
    for (CoinBigIndex e = lp.start[col]; e < lp.start[col + 1]; ++e) {
      s.basis(lp.index[e], k) = lp.value[e];
    }
    if (col >= lp.force_columns) {
      s.cost[k] = 1.0;
    } else {
      s.basic_force[k] = 1.0;
    }
  }
  s.small = R == Lu6::kN;
  if (s.small) {
    s.lu6.compute(s.basis);
  } else {
    s.lu.compute(s.basis);
  }
  s.b = Eigen::Map<const Eigen::VectorXd>(lp.rhs, R);
  luSolve(s, s.b, &s.x);

  // Primal: the basic forces (cut to >= 0) and the slack they leave.
  out->force.assign(lp.force_columns, 0.0);
  for (int k = 0; k < R; ++k) {
    const int col = basis[k];
    if (col < lp.force_columns) {
      if (!std::isfinite(s.x[k])) return;
      out->force[col] = std::max(0.0, s.x[k]);
    }
  }
  Eigen::VectorXd& r = s.y;  // reused below as the dual; here the residual b − A f
  r = s.b;
  for (int k = 0; k < R; ++k) {
    const int col = basis[k];
    if (col >= lp.force_columns) continue;
    const double f = out->force[col];
    if (f == 0.0) continue;
    for (CoinBigIndex e = lp.start[col]; e < lp.start[col + 1]; ++e) {
      r[lp.index[e]] -= lp.value[e] * f;
    }
  }
  const int objects = R / 6;
  out->residual.assign(objects, 0.0);
  double total = 0.0;
  for (int i = 0; i < R; ++i) {
    out->residual[i / 6] += std::abs(r[i]);
    total += std::abs(r[i]);
  }
  if (!std::isfinite(total)) return;
  if (total <= 0.5 * tolerance) {
    out->verdict = LpVerdict::kMotionless;
    return;
  }

  // One object: its residual is the optimum, so a lower bound above the tolerance decides.
  // More objects: the basis must be the unique optimum.
  const bool single = objects == 1;
  if (single && !(total > tolerance + kClpSlack)) return;
  luSolveTransposed(&s, s.cost, &s.y);
  if (!s.y.allFinite()) return;
  if (!single && !uniqueOptimum(lp, basis, &s)) return;
  // Weak duality with y' = y − shift·w (w from B^T w = 1 on basic force columns): a_j^T y' < 0
  // for every force column, so for feasible (f, s): b^T y' <= max(1, max |y'_r|) sum(s).
  luSolveTransposed(&s, s.basic_force, &s.w);
  s.w = s.y - kDualShift * s.w;
  if (!s.w.allFinite()) return;
  for (int col = 0; col < lp.force_columns; ++col) {
    double dot = 0.0, size = 0.0;
    for (CoinBigIndex e = lp.start[col]; e < lp.start[col + 1]; ++e) {
      const double term = lp.value[e] * s.w[lp.index[e]];
      dot += term;
      size += std::abs(term);
    }
    if (!(dot <= -kStrictDual * (1.0 + size))) return;
  }
  const double M = std::max(1.0, s.w.cwiseAbs().maxCoeff());
  const double lower =
      s.b.dot(s.w) / M - kStrictDual * (1.0 + s.b.cwiseAbs().dot(s.w.cwiseAbs()));
  // T is the optimum (within CLP's own accuracy).
  if (!(total - lower <= 1e-7 * (1.0 + total))) return;
  if (single && !(lower > tolerance + kClpSlack)) return;
  // Each object's residual is that of the unique optimum: decided unless within CLP's
  // accuracy of the threshold.
  if (!single) {
    for (double residual : out->residual) {
      if (!(std::abs(residual - tolerance) > kClpSlack)) return;
    }
  }
  out->verdict = LpVerdict::kOptimal;
}

void basisOf(ClpSimplex& model, int rows, int cols, std::vector<int>* basis) {
  basis->clear();
  for (int j = 0; j < cols; ++j) {
    if (model.getColumnStatus(j) == ClpSimplex::basic) basis->push_back(j);
  }
  for (int r = 0; r < rows; ++r) {
    if (model.getRowStatus(r) == ClpSimplex::basic) basis->push_back(cols + r);
  }
  if (static_cast<int>(basis->size()) != rows) basis->clear();
}

}  // namespace cairn::reasoning::detail
