#include "lp_start_guard.h"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>

namespace cairn::reasoning::detail {

bool wellConditionedStart(const ComponentLp& lp, const std::vector<int>& basis) {
  const int R = lp.rows;
  if (R <= 0 || static_cast<int>(basis.size()) != R) return false;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(R, R);
  std::vector<char> seen(static_cast<size_t>(lp.cols + R), 0);
  for (int k = 0; k < R; ++k) {
    const int col = basis[k];
    if (col < 0 || col >= lp.cols + R || seen[static_cast<size_t>(col)]) return false;
    seen[static_cast<size_t>(col)] = 1;
    if (col >= lp.cols) {
      b(col - lp.cols, k) = 1.0;  // row logical
      continue;
    }
    for (CoinBigIndex e = lp.start[col]; e < lp.start[col + 1]; ++e) {
      b(lp.index[e], k) = lp.value[e];
    }
  }
  if (!b.allFinite()) return false;
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(b).singularValues();
  const double largest = s[0], smallest = s[R - 1];
  return largest > 0.0 && smallest * kMaxStartCondition >= largest;
}

bool finiteLp(const ComponentLp& lp, CoinBigIndex entries) {
  for (CoinBigIndex e = 0; e < entries; ++e) {
    if (!std::isfinite(lp.value[e])) return false;
  }
  for (int r = 0; r < lp.rows; ++r) {
    if (!std::isfinite(lp.rhs[r])) return false;
  }
  return true;
}

}  // namespace cairn::reasoning::detail
