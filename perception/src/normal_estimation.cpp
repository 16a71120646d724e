#include "normal_estimation.h"

#include "cpu_features.h"

#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <immintrin.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>
#include <utility>

namespace cairn::perception::detail {

namespace {

// The plane of a neighbourhood: the eigenvector of the smallest eigenvalue of its covariance,
// turned towards the camera at the origin; curvature λ0 / (λ0 + λ1 + λ2).
PointNormal planeOf(const Eigen::Matrix3d& scatter, const Eigen::Vector3d& at) {
  PointNormal out;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(scatter);
  const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(0.0);
  const double sum = lambda.sum();
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (!(sum > 0.0) || !n.allFinite() || n.norm() < 0.5) return out;
  n.normalize();
  if (n.dot(-at) < 0.0) n = -n;
  out.normal = n;
  out.curvature = lambda(0) / sum;
  out.valid = true;
  return out;
}

// The positions j in [b, e) with ((x_j - qx)² + (y_j - qy)²) + (z_j - qz)² < r2 (the sum as
// Eigen's squaredNorm), written to out in ascending order; returns their number. Two or four
// points per step (SSE2, AVX2); the same result either way.
using SelectFn = std::size_t (*)(const double*, const double*, const double*, std::size_t,
                                 std::size_t, const double*, double, int*);

std::size_t selectWithinSse2(const double* x, const double* y, const double* z, std::size_t b,
                             std::size_t e, const double* q, double r2, int* out) {
  const __m128d qx = _mm_set1_pd(q[0]), qy = _mm_set1_pd(q[1]), qz = _mm_set1_pd(q[2]);
  const __m128d rr = _mm_set1_pd(r2);
  std::size_t k = 0, j = b;
  for (; j + 2 <= e; j += 2) {
    const __m128d ex = _mm_sub_pd(_mm_loadu_pd(x + j), qx);
    const __m128d ey = _mm_sub_pd(_mm_loadu_pd(y + j), qy);
    const __m128d ez = _mm_sub_pd(_mm_loadu_pd(z + j), qz);
    const __m128d d2 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(ex, ex), _mm_mul_pd(ey, ey)),
                                  _mm_mul_pd(ez, ez));
    const int mask = _mm_movemask_pd(_mm_cmplt_pd(d2, rr));
    out[k] = static_cast<int>(j);
    k += static_cast<std::size_t>(mask & 1);
    out[k] = static_cast<int>(j + 1);
    k += static_cast<std::size_t>(mask >> 1);
  }
  for (; j < e; ++j) {
    const double ex = x[j] - q[0], ey = y[j] - q[1], ez = z[j] - q[2];
    out[k] = static_cast<int>(j);
    k += (ex * ex + ey * ey) + ez * ez < r2 ? 1 : 0;
  }
  return k;
}

// Bit k set: point at + k of (x, y, z) is within the radius of q (squared distance < r2; the
// sum as Eigen's squaredNorm). q and r2 broadcast.
__attribute__((target("avx2"), always_inline)) inline unsigned nearMask4(
    const double* x, const double* y, const double* z, std::size_t at, __m256d qx, __m256d qy,
    __m256d qz, __m256d rr) {
  const __m256d ex = _mm256_sub_pd(_mm256_loadu_pd(x + at), qx);
  const __m256d ey = _mm256_sub_pd(_mm256_loadu_pd(y + at), qy);
  const __m256d ez = _mm256_sub_pd(_mm256_loadu_pd(z + at), qz);
  const __m256d d2 = _mm256_add_pd(
      _mm256_add_pd(_mm256_mul_pd(ex, ex), _mm256_mul_pd(ey, ey)), _mm256_mul_pd(ez, ez));
  return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(d2, rr, _CMP_LT_OQ)));
}

__attribute__((target("avx2"))) std::size_t selectWithinAvx2(const double* x, const double* y,
                                                              const double* z, std::size_t b,
                                                              std::size_t e, const double* q,
                                                              double r2, int* out) {
  const __m256d qx = _mm256_set1_pd(q[0]), qy = _mm256_set1_pd(q[1]), qz = _mm256_set1_pd(q[2]);
  const __m256d rr = _mm256_set1_pd(r2);
  std::size_t k = 0, j = b;
  for (; j + 4 <= e; j += 4) {
    for (unsigned mask = nearMask4(x, y, z, j, qx, qy, qz, rr); mask != 0; mask &= mask - 1)
      out[k++] = static_cast<int>(j) + __builtin_ctz(mask);
  }
  for (; j < e; ++j) {
    const double ex = x[j] - q[0], ey = y[j] - q[1], ez = z[j] - q[2];
    out[k] = static_cast<int>(j);
    k += (ex * ex + ey * ey) + ez * ez < r2 ? 1 : 0;
  }
  return k;
}

SelectFn selectWithin() {
  static const SelectFn fn = cpuHasAvx2() ? selectWithinAvx2 : selectWithinSse2;
  return fn;
}

// The moments of the offsets d = p_j - q over the points near[0, count), summed in that order:
// out = {Σd0, Σd1, Σd2, Σd0², Σd0 d1, Σd0 d2, Σd1², Σd1 d2, Σd2²}. xyz1: the points as
// (x, y, z, 1) quadruples.
using MomentsFn = void (*)(const double*, const int*, int, const double*, double*);

void momentsScalar(const double* xyz1, const int* near, int count, const double* q,
                   double* out) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;
  double m00 = 0.0, m01 = 0.0, m02 = 0.0, m11 = 0.0, m12 = 0.0, m22 = 0.0;
  for (int t = 0; t < count; ++t) {
    const double* p = xyz1 + 4 * static_cast<std::size_t>(near[t]);
    const double d0 = p[0] - q[0], d1 = p[1] - q[1], d2 = p[2] - q[2];
    s0 += d0;
    s1 += d1;
    s2 += d2;
    m00 += d0 * d0;
    m01 += d0 * d1;
    m02 += d0 * d2;
    m11 += d1 * d1;
    m12 += d1 * d2;
    m22 += d2 * d2;
  }
  const double r[9] = {s0, s1, s2, m00, m01, m02, m11, m12, m22};
  std::copy(r, r + 9, out);
}

// The same sums, each still sequential over the points, two vectors of four at a time:
// (m00, m01, m02, s0) += d0 (d0, d1, d2, 1) and (m11, m12, m22, s1) += (d1, d1, d2, d1) (d1, d2,
// d2, 1); products with 1 are exact, so every sum gets the same terms as momentsScalar's.
__attribute__((target("avx2"))) void momentsAvx2(const double* xyz1, const int* near, int count,
                                                 const double* q, double* out) {
  const __m256d q4 = _mm256_set_pd(0.0, q[2], q[1], q[0]);
  __m256d a = _mm256_setzero_pd(), b = _mm256_setzero_pd();
  double s2 = 0.0;
  for (int t = 0; t < count; ++t) {
    const __m256d d = _mm256_sub_pd(
        _mm256_loadu_pd(xyz1 + 4 * static_cast<std::size_t>(near[t])), q4);  // (d0, d1, d2, 1)
    const __m256d d0 = _mm256_permute4x64_pd(d, 0x00);                       // d0 d0 d0 d0
    const __m256d u = _mm256_permute4x64_pd(d, 0x65);                        // d1 d1 d2 d1
    const __m256d v = _mm256_permute4x64_pd(d, 0xE9);                        // d1 d2 d2 1
    a = _mm256_add_pd(a, _mm256_mul_pd(d0, d));
    b = _mm256_add_pd(b, _mm256_mul_pd(u, v));
    s2 += _mm_cvtsd_f64(_mm256_extractf128_pd(d, 1));
  }
  double av[4], bv[4];
  _mm256_storeu_pd(av, a);
  _mm256_storeu_pd(bv, b);
  const double r[9] = {av[3], bv[3], s2, av[0], av[1], av[2], bv[0], bv[1], bv[2]};
  std::copy(r, r + 9, out);
}

// Writes a query's sums back to its state (a, b: the vectors; s2 in lane 2 of c).
__attribute__((target("avx2"), always_inline)) inline void storeMomentState(__m256d a, __m256d b,
                                                                            __m256d c,
                                                                            double* state) {
  _mm256_storeu_pd(state, a);
  _mm256_storeu_pd(state + 4, b);
  double cv[4];
  _mm256_storeu_pd(cv, c);
  state[8] = cv[2];
}

// The moments' step of point i (of xyz1, offset by q4) into one query's sums a, bq, c and its
// count n (a macro: a lambda would not be compiled for AVX2).
#define CAIRN_ADD_MOMENTS(i, q4, a, bq, c, n)                                   \
  {                                                                             \
    const __m256d d = _mm256_sub_pd(_mm256_loadu_pd(xyz1 + 4 * (i)), q4);       \
    const __m256d d0 = _mm256_permute4x64_pd(d, 0x00); /* d0 d0 d0 d0 */        \
    const __m256d u = _mm256_permute4x64_pd(d, 0x65);  /* d1 d1 d2 d1 */        \
    const __m256d v = _mm256_permute4x64_pd(d, 0xE9);  /* d1 d2 d2 1 */         \
    a = _mm256_add_pd(a, _mm256_mul_pd(d0, d));                                 \
    bq = _mm256_add_pd(bq, _mm256_mul_pd(u, v));                                \
    c = _mm256_add_pd(c, d); /* lane 2: s2 + d2 */                             \
    ++n;                                                                        \
  }

// selectWithinAvx2 and momentsAvx2 in one pass: the moments of the offsets from q of the points
// of [b, e) within the radius, added to state (a = (m00, m01, m02, s0), b = (m11, m12, m22, s1),
// s2: the vectors of momentsAvx2 and its scalar, carried over the calls of one query) in the
// order selectWithin would list them; returns their number. The same operations on the same
// values in the same order as the two functions one after the other.
__attribute__((target("avx2"))) std::size_t selectMomentsAvx2(const double* x, const double* y,
                                                               const double* z, const double* xyz1,
                                                               std::size_t b, std::size_t e,
                                                               const double* q, double r2,
                                                               double* state) {
  const __m256d qx = _mm256_set1_pd(q[0]), qy = _mm256_set1_pd(q[1]), qz = _mm256_set1_pd(q[2]);
  const __m256d rr = _mm256_set1_pd(r2);
  const double q4a[4] = {q[0], q[1], q[2], 0.0};
  const __m256d q4 = _mm256_loadu_pd(q4a);
  __m256d a = _mm256_loadu_pd(state), bb = _mm256_loadu_pd(state + 4);
  // s2 in lane 2 of c, which adds the whole offset (d0, d1, d2, 1): its lane 2 gets the same
  // sums as an _mm_add_sd of the low lane of d's upper half; the other lanes are not used.
  __m256d c = _mm256_set_pd(0.0, state[8], 0.0, 0.0);
  std::size_t count = 0, j = b;
  for (; j + 4 <= e; j += 4) {
    for (unsigned mask = nearMask4(x, y, z, j, qx, qy, qz, rr); mask != 0; mask &= mask - 1)
      CAIRN_ADD_MOMENTS(j + static_cast<std::size_t>(__builtin_ctz(mask)), q4, a, bb, c, count)
  }
  for (; j < e; ++j) {
    const double ex = x[j] - q[0], ey = y[j] - q[1], ez = z[j] - q[2];
    if ((ex * ex + ey * ey) + ez * ez < r2) CAIRN_ADD_MOMENTS(j, q4, a, bb, c, count)
  }
  storeMomentState(a, bb, c, state);
  return count;
}

// selectMomentsAvx2 for two queries at once over the same points: each point is loaded and
// offset once per query, and the two queries' sums are two independent chains (one query's
// additions wait for each other, four cycles apart; two queries fill those cycles). Each
// query's sums get the same operations in the same order as selectMomentsAvx2's; qa / qb,
// r2, state_a / state_b as there; returns the two counts in *count_a, *count_b.
__attribute__((target("avx2"))) void selectMoments2Avx2(const double* x, const double* y,
                                                        const double* z, const double* xyz1,
                                                        std::size_t b, std::size_t e,
                                                        const double* qa, const double* qb,
                                                        double r2, double* state_a,
                                                        double* state_b, std::size_t* count_a,
                                                        std::size_t* count_b) {
  const __m256d rr = _mm256_set1_pd(r2);
  const __m256d qax = _mm256_set1_pd(qa[0]), qay = _mm256_set1_pd(qa[1]),
                qaz = _mm256_set1_pd(qa[2]);
  const __m256d qbx = _mm256_set1_pd(qb[0]), qby = _mm256_set1_pd(qb[1]),
                qbz = _mm256_set1_pd(qb[2]);
  const double q4a_[4] = {qa[0], qa[1], qa[2], 0.0}, q4b_[4] = {qb[0], qb[1], qb[2], 0.0};
  const __m256d q4a = _mm256_loadu_pd(q4a_), q4b = _mm256_loadu_pd(q4b_);
  __m256d aa = _mm256_loadu_pd(state_a), ba = _mm256_loadu_pd(state_a + 4);
  __m256d ab = _mm256_loadu_pd(state_b), bb = _mm256_loadu_pd(state_b + 4);
  __m256d ca = _mm256_set_pd(0.0, state_a[8], 0.0, 0.0);
  __m256d cb = _mm256_set_pd(0.0, state_b[8], 0.0, 0.0);
  std::size_t na = 0, nb = 0, j = b;
  for (; j + 4 <= e; j += 4) {
    unsigned mask_a = nearMask4(x, y, z, j, qax, qay, qaz, rr);
    unsigned mask_b = nearMask4(x, y, z, j, qbx, qby, qbz, rr);
    while (mask_a != 0 && mask_b != 0) {  // interleaved: independent chains
      CAIRN_ADD_MOMENTS(j + static_cast<std::size_t>(__builtin_ctz(mask_a)), q4a, aa, ba, ca, na)
      CAIRN_ADD_MOMENTS(j + static_cast<std::size_t>(__builtin_ctz(mask_b)), q4b, ab, bb, cb, nb)
      mask_a &= mask_a - 1;
      mask_b &= mask_b - 1;
    }
    for (; mask_a != 0; mask_a &= mask_a - 1)
      CAIRN_ADD_MOMENTS(j + static_cast<std::size_t>(__builtin_ctz(mask_a)), q4a, aa, ba, ca, na)
    for (; mask_b != 0; mask_b &= mask_b - 1)
      CAIRN_ADD_MOMENTS(j + static_cast<std::size_t>(__builtin_ctz(mask_b)), q4b, ab, bb, cb, nb)
  }
  for (; j < e; ++j) {
    const double exa = x[j] - qa[0], eya = y[j] - qa[1], eza = z[j] - qa[2];
    if ((exa * exa + eya * eya) + eza * eza < r2) CAIRN_ADD_MOMENTS(j, q4a, aa, ba, ca, na)
    const double exb = x[j] - qb[0], eyb = y[j] - qb[1], ezb = z[j] - qb[2];
    if ((exb * exb + eyb * eyb) + ezb * ezb < r2) CAIRN_ADD_MOMENTS(j, q4b, ab, bb, cb, nb)
  }
  storeMomentState(aa, ba, ca, state_a);
  storeMomentState(ab, bb, cb, state_b);
  *count_a += na;
  *count_b += nb;
}
#undef CAIRN_ADD_MOMENTS

MomentsFn moments() {
  static const MomentsFn fn = cpuHasAvx2() ? momentsAvx2 : momentsScalar;
  return fn;
}

// Radius neighbourhoods on a uniform grid of cells `radius` wide: the points sorted by cell (a
// stable counting sort: by cell key, then by index), a cell key that makes the three cells along
// z of one (x, y) column consecutive, so a query reads nine key ranges. The sorted points are
// kept by coordinate (double) for a vectorized distance test.
class CellGrid {
 public:
  CellGrid(const std::vector<Eigen::Vector3f>& points, double radius) {
    lo_ = points.front().cast<double>();
    Eigen::Vector3d hi = lo_;
    for (const Eigen::Vector3f& p : points) {
      lo_ = lo_.cwiseMin(p.cast<double>());
      hi = hi.cwiseMax(p.cast<double>());
    }
    // Cells at least `radius` wide (a neighbour is at most one cell away), and at most 2^20 of
    // them per axis however far apart the points are; two cells of margin on each side.
    const double cell = std::max(radius, (hi - lo_).maxCoeff() / static_cast<double>(1 << 20));
    inv_cell_ = 1.0 / cell;
    lo_ -= Eigen::Vector3d::Constant(2.0 * cell);
    for (int a = 0; a < 3; ++a)
      dims_[a] = static_cast<std::int64_t>((hi[a] - lo_[a]) * inv_cell_) + 3;
    const std::size_t n = points.size();
    std::vector<std::int64_t> keys(n);
    for (std::size_t i = 0; i < n; ++i) keys[i] = key(cellOf(points[i].cast<double>()));
    // The order of (key, index) pairs: a counting sort over the cells when there are not too
    // many of them (the usual case), else a comparison sort; both give the same order.
    std::vector<int> order(n);
    const std::int64_t cells = dims_[0] * dims_[1] * dims_[2];
    if (cells <= static_cast<std::int64_t>(8 * n + 4096)) {
      std::vector<int> start(static_cast<std::size_t>(cells) + 1, 0);
      for (std::int64_t k : keys) ++start[static_cast<std::size_t>(k) + 1];
      for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
      for (std::size_t i = 0; i < n; ++i)
        order[static_cast<std::size_t>(start[static_cast<std::size_t>(keys[i])]++)] =
            static_cast<int>(i);
    } else {
      std::vector<std::pair<std::int64_t, int>> pairs(n);
      for (std::size_t i = 0; i < n; ++i) pairs[i] = {keys[i], static_cast<int>(i)};
      std::sort(pairs.begin(), pairs.end());
      for (std::size_t i = 0; i < n; ++i) order[i] = pairs[i].second;
    }
    key_.resize(n);
    x_.resize(n);
    y_.resize(n);
    z_.resize(n);
    xyz1_.resize(4 * n);
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t i = static_cast<std::size_t>(order[j]);
      key_[j] = keys[i];
      x_[j] = points[i].x();
      y_[j] = points[i].y();
      z_[j] = points[i].z();
      xyz1_[4 * j] = x_[j];
      xyz1_[4 * j + 1] = y_[j];
      xyz1_[4 * j + 2] = z_[j];
      xyz1_[4 * j + 3] = 1.0;
    }
    // The occupied cells: their points' range in the sorted arrays and bounding box.
    for (std::size_t j = 0; j < n;) {
      Cell c;
      c.key = key_[j];
      c.begin = j;
      c.lo[0] = c.hi[0] = x_[j];
      c.lo[1] = c.hi[1] = y_[j];
      c.lo[2] = c.hi[2] = z_[j];
      for (; j < n && key_[j] == c.key; ++j) {
        c.lo[0] = std::min(c.lo[0], x_[j]), c.hi[0] = std::max(c.hi[0], x_[j]);
        c.lo[1] = std::min(c.lo[1], y_[j]), c.hi[1] = std::max(c.hi[1], y_[j]);
        c.lo[2] = std::min(c.lo[2], z_[j]), c.hi[2] = std::max(c.hi[2], z_[j]);
      }
      c.end = j;
      cells_.push_back(c);
    }
    // The first occupied cell of each (x, y) column, or the next column's (a key's column is
    // key / dims_[2]): a query's nine key ranges start there without a search.
    // Only when there are not too many columns (the usual case; else a binary search).
    const std::int64_t columns = dims_[0] * dims_[1];
    if (columns > static_cast<std::int64_t>(8 * n + 4096)) return;
    column_start_.assign(static_cast<std::size_t>(columns) + 1, cells_.size());
    for (std::size_t i = cells_.size(); i-- > 0;)
      column_start_[static_cast<std::size_t>(cells_[i].key / dims_[2])] = i;
    for (std::size_t c = static_cast<std::size_t>(columns); c-- > 0;)
      column_start_[c] = std::min(column_start_[c], column_start_[c + 1]);
  }

  // Calls fn(cell) for the cells around q (the 3 x 3 x 3 block, in key order) whose points'
  // bounding box is nearer to q than the radius (squared gap < r2).
  template <class Fn>
  void forEachNearCell(const double q3[3], double r2, Fn&& fn) const {
    forEachNearCell2(q3, q3, r2, std::forward<Fn>(fn));
  }

  // The same for two queries in one cell: the cells that either keeps, once each.
  template <class Fn>
  void forEachNearCell2(const double q3[3], const double p3[3], double r2, Fn&& fn) const {
    auto gap2 = [](const Cell& cell, const double* q) {
      double g2 = 0.0;
      for (int a = 0; a < 3; ++a) {
        const double below = cell.lo[a] - q[a], above = q[a] - cell.hi[a];
        const double g = below > 0.0 ? below : (above > 0.0 ? -above : 0.0);
        g2 += g * g;
      }
      return g2;
    };
    const std::array<std::int64_t, 3> c = cellOf(Eigen::Vector3d(q3[0], q3[1], q3[2]));
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::int64_t first = key({c[0] + dx, c[1] + dy, c[2] - 1});
        const std::int64_t last = key({c[0] + dx, c[1] + dy, c[2] + 1});
        // The first cell with key >= first (std::lower_bound's), from the column's first cell.
        auto it = cells_.begin();
        if (!column_start_.empty()) {
          const std::size_t column = static_cast<std::size_t>(first / dims_[2]);
          it += static_cast<std::ptrdiff_t>(column_start_[column]);
          while (it != cells_.end() && it->key < first) ++it;
        } else {
          it = std::lower_bound(cells_.begin(), cells_.end(), first,
                                [](const Cell& a, std::int64_t k) { return a.key < k; });
        }
        for (; it != cells_.end() && it->key <= last; ++it) {
          if (gap2(*it, q3) < r2 || (p3 != q3 && gap2(*it, p3) < r2)) fn(*it);
        }
      }
    }
  }

  // The cell key of q's cell (forEachNearCell's centre).
  std::int64_t centerKey(const Eigen::Vector3d& q) const { return key(cellOf(q)); }

  // withinMoments for two queries in the same cell (centerKey equal): the cells around it in
  // the same order, each visited once for both when either query's test (forEachNearCell's)
  // keeps it. The other query finds no point there (forEachNearCell skips a cell only when
  // every point's squared distance is at least the radius's), so each gets the sums of
  // withinMoments. Returns the counts in *count_a, *count_b, the sums in ma, mb.
  void withinMoments2(const Eigen::Vector3d& qa, const Eigen::Vector3d& qb, double r2,
                      std::size_t* count_a, std::size_t* count_b, double* ma,
                      double* mb) const {
    const double qa3[3] = {qa.x(), qa.y(), qa.z()}, qb3[3] = {qb.x(), qb.y(), qb.z()};
    double state_a[9] = {}, state_b[9] = {};
    std::size_t na = 0, nb = 0;
    forEachNearCell2(qa3, qb3, r2, [&](const Cell& cell) {
      selectMoments2Avx2(x_.data(), y_.data(), z_.data(), xyz1_.data(), cell.begin, cell.end,
                         qa3, qb3, r2, state_a, state_b, &na, &nb);
    });
    unpackMoments(state_a, ma);
    unpackMoments(state_b, mb);
    *count_a = na;
    *count_b = nb;
  }

  // The positions (in the sorted arrays) of the points within `radius` of q (squared distance
  // < r2), in the order of the sorted arrays, in out[0, count); returns count. `out` has room
  // for size() values. Cells whose points' bounding box is not nearer than the radius are
  // skipped: every point in them has each coordinate difference at least the box's (rounding is
  // monotone), so its squared distance, summed in the same order, is at least the box's.
  std::size_t within(const Eigen::Vector3d& q, double r2, int* out) const {
    const double q3[3] = {q.x(), q.y(), q.z()};
    const SelectFn select = selectWithin();
    std::size_t count = 0;
    forEachNearCell(q3, r2, [&](const Cell& cell) {
      count += select(x_.data(), y_.data(), z_.data(), cell.begin, cell.end, q3, r2, out + count);
    });
    return count;
  }

  // With AVX2: the moments (momentsAvx2's sums) of the offsets from q of the points within the
  // radius, in the order within() lists them, without listing them; returns their number and
  // the sums in m (as momentsAvx2's out).
  std::size_t withinMoments(const Eigen::Vector3d& q, double r2, double* m) const {
    const double q3[3] = {q.x(), q.y(), q.z()};
    double state[9] = {};
    std::size_t count = 0;
    forEachNearCell(q3, r2, [&](const Cell& cell) {
      count += selectMomentsAvx2(x_.data(), y_.data(), z_.data(), xyz1_.data(), cell.begin,
                                 cell.end, q3, r2, state);
    });
    unpackMoments(state, m);
    return count;
  }

  std::size_t size() const { return key_.size(); }

  // selectMomentsAvx2's state (a = (m00, m01, m02, s0), b = (m11, m12, m22, s1), s2) as
  // momentsAvx2's out.
  static void unpackMoments(const double* state, double* m) {
    const double r[9] = {state[3], state[7], state[8], state[0], state[1],
                         state[2], state[4], state[5], state[6]};
    std::copy(r, r + 9, m);
  }
  const double* xyz1() const { return xyz1_.data(); }

 private:
  std::array<std::int64_t, 3> cellOf(const Eigen::Vector3d& p) const {
    std::array<std::int64_t, 3> c{};
    for (int a = 0; a < 3; ++a) {
      const auto i = static_cast<std::int64_t>((p[a] - lo_[a]) * inv_cell_);
      c[a] = std::clamp<std::int64_t>(i, 1, dims_[a] - 2);
    }
    return c;
  }
  std::int64_t key(const std::array<std::int64_t, 3>& c) const {
    return (c[0] * dims_[1] + c[1]) * dims_[2] + c[2];
  }

  double inv_cell_ = 1.0;
  Eigen::Vector3d lo_;
  std::array<std::int64_t, 3> dims_{};
  std::vector<std::int64_t> key_;  // cell key of each sorted point, ascending
  std::vector<double> x_, y_, z_;  // the sorted points by coordinate
  std::vector<double> xyz1_;       // the sorted points as (x, y, z, 1)
  struct Cell {
    std::int64_t key;
    std::size_t begin, end;    // the cell's points in the sorted arrays
    double lo[3], hi[3];       // their bounding box
  };
  std::vector<Cell> cells_;  // the occupied cells, by key
  std::vector<std::size_t> column_start_;  // per (x, y) column: its first cell in cells_ (or later)
};

std::vector<PointNormal> radiusNormals(const std::vector<Eigen::Vector3f>& points,
                                       const std::vector<int>& query, double radius) {
  std::vector<PointNormal> out(query.size());
  const CellGrid grid(points, radius);
  const double r2 = radius * radius;
  const MomentsFn sums = moments();
  // AVX2: selection and moments in one pass (selectWithinAvx2 then momentsAvx2, fused).
  const bool fused = sums == momentsAvx2 && selectWithin() == selectWithinAvx2;
  // Room for every point, plus one: the selection writes one position past its count.
  std::unique_ptr<int[]> near(new int[grid.size() + 1]);
  auto queryPoint = [&](std::size_t i) {
    return points[static_cast<std::size_t>(query[i])].cast<double>().eval();
  };
  // Query i's normal from the moments m of its `count` neighbours' offsets from it
  // (centimetres, not metres from the camera: no cancellation), summed in the neighbours'
  // order; the second moments' six distinct entries.
  auto finish = [&](std::size_t i, const double* m, std::size_t count) {
    if (count < 3) return;
    const double s0 = m[0], s1 = m[1], s2 = m[2], m00 = m[3], m01 = m[4], m02 = m[5], m11 = m[6],
                 m12 = m[7], m22 = m[8];
    Eigen::Matrix3d second;
    second << m00, m01, m02, m01, m11, m12, m02, m12, m22;
    const double n = static_cast<double>(static_cast<int>(count));
    const Eigen::Vector3d mean = Eigen::Vector3d(s0, s1, s2) / n;
    out[i] = planeOf(second / n - mean * mean.transpose(), queryPoint(i));
  };
  if (!fused) {
    for (std::size_t i = 0; i < query.size(); ++i) {
      const Eigen::Vector3d q = queryPoint(i);
      const std::size_t count = grid.within(q, r2, near.get());
      if (count < 3) continue;
      const double q3[3] = {q.x(), q.y(), q.z()};
      double m[9];
      sums(grid.xyz1(), near.get(), static_cast<int>(count), q3, m);
      finish(i, m, count);
    }
    return out;
  }
  // Fused: the queries in cell order, two of one cell at a time (each query's sums are its
  // own, so the order of the queries changes nothing).
  std::vector<std::pair<std::int64_t, std::size_t>> by_cell(query.size());
  for (std::size_t i = 0; i < query.size(); ++i) by_cell[i] = {grid.centerKey(queryPoint(i)), i};
  std::sort(by_cell.begin(), by_cell.end());
  for (std::size_t k = 0; k < by_cell.size();) {
    const std::size_t i = by_cell[k].second;
    double m[9];
    if (k + 1 < by_cell.size() && by_cell[k + 1].first == by_cell[k].first) {
      const std::size_t j = by_cell[k + 1].second;
      double mj[9];
      std::size_t ci = 0, cj = 0;
      grid.withinMoments2(queryPoint(i), queryPoint(j), r2, &ci, &cj, m, mj);
      finish(i, m, ci);
      finish(j, mj, cj);
      k += 2;
    } else {
      finish(i, m, grid.withinMoments(queryPoint(i), r2, m));
      k += 1;
    }
  }
  return out;
}

// k nearest neighbours: PCL's NormalEstimation on a kd-tree.
std::vector<PointNormal> nearestNormals(const std::vector<Eigen::Vector3f>& points,
                                        const std::vector<int>& query, int neighbors) {
  std::vector<PointNormal> out(query.size());
  pcl::PointCloud<pcl::PointXYZ>::Ptr surface(new pcl::PointCloud<pcl::PointXYZ>);
  surface->reserve(points.size());
  for (const Eigen::Vector3f& p : points) surface->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::PointCloud<pcl::PointXYZ>::Ptr input(new pcl::PointCloud<pcl::PointXYZ>);
  input->reserve(query.size());
  for (int i : query) input->push_back((*surface)[static_cast<std::size_t>(i)]);

  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimator;
  estimator.setInputCloud(input);
  estimator.setSearchSurface(surface);
  estimator.setSearchMethod(tree);
  estimator.setKSearch(neighbors);
  estimator.setViewPoint(0.0f, 0.0f, 0.0f);
  pcl::PointCloud<pcl::Normal> normals;
  estimator.compute(normals);
  for (std::size_t i = 0; i < query.size() && i < normals.size(); ++i) {
    const pcl::Normal& n = normals[i];
    const Eigen::Vector3d v(n.normal_x, n.normal_y, n.normal_z);
    if (!v.allFinite() || !std::isfinite(n.curvature) || v.norm() < 0.5) continue;
    out[i].normal = v.normalized();
    out[i].curvature = n.curvature;
    out[i].valid = true;
  }
  return out;
}

}  // namespace

std::vector<PointNormal> estimateNormals(const std::vector<Eigen::Vector3f>& points,
                                         const std::vector<int>& query, double radius,
                                         int neighbors) {
  if (points.size() < 3 || query.empty()) return std::vector<PointNormal>(query.size());
  if (neighbors > 0) return nearestNormals(points, query, neighbors);
  return radiusNormals(points, query, radius);
}

}  // namespace cairn::perception::detail
