#include "fit_kernels.h"

#include "cpu_features.h"
#include "target_clones.h"

#include <immintrin.h>

// Compiled with -fno-math-errno -fno-trapping-math (perception/CMakeLists.txt): square roots and
// selects vectorize; no reassociation beyond the explicit lanes.

namespace cairn::perception::detail {
namespace {
constexpr std::size_t kLanes = 8;
}  // namespace

namespace {
void kasaSumsPortable(const double* x, const double* y, std::size_t n, double mx, double my,
                      double out[9]) {
  double acc[9][kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (std::size_t j = 0; j < kLanes; ++j) {
      const double dx = x[i + j] - mx, dy = y[i + j] - my, s = dx * dx + dy * dy;
      acc[0][j] += dx * dx;
      acc[1][j] += dx * dy;
      acc[2][j] += dx;
      acc[3][j] += dy * dy;
      acc[4][j] += dy;
      acc[5][j] += 1.0;
      acc[6][j] += dx * s;
      acc[7][j] += dy * s;
      acc[8][j] += s;
    }
  for (; i < n; ++i) {
    const double dx = x[i] - mx, dy = y[i] - my, s = dx * dx + dy * dy;
    acc[0][0] += dx * dx;
    acc[1][0] += dx * dy;
    acc[2][0] += dx;
    acc[3][0] += dy * dy;
    acc[4][0] += dy;
    acc[5][0] += 1.0;
    acc[6][0] += dx * s;
    acc[7][0] += dy * s;
    acc[8][0] += s;
  }
  for (int k = 0; k < 9; ++k) {
    double sum = 0.0;
    for (std::size_t j = 0; j < kLanes; ++j) sum += acc[k][j];
    out[k] = sum;
  }
}
}  // namespace

#define CAIRN_CIRCLE_STEP(J)                                           \
  {                                                                    \
    const double dx = x[p] - cx, dy = y[p] - cy;                       \
    const double len = __builtin_sqrt(dx * dx + dy * dy);              \
    const double dev = len - r;                                        \
    const bool ok = len >= 1e-9 && dev <= band && -dev <= band;        \
    const double inv = ok ? 1.0 / len : 0.0;                           \
    const double jx = -dx * inv, jy = -dy * inv, j1 = ok ? -1.0 : 0.0; \
    const double e = ok ? dev : 0.0;                                   \
    acc[0][J] += jx * jx;                                              \
    acc[1][J] += jx * jy;                                              \
    acc[2][J] += jx * j1;                                              \
    acc[3][J] += jy * jy;                                              \
    acc[4][J] += jy * j1;                                              \
    acc[5][J] += j1 * j1;                                              \
    acc[6][J] += jx * e;                                               \
    acc[7][J] += jy * e;                                               \
    acc[8][J] += j1 * e;                                               \
  }

namespace {
void circleStepSumsPortable(const double* x, const double* y, std::size_t n, double cx, double cy,
                            double r, double band, double out[9]) {
  double acc[9][kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (std::size_t j = 0; j < kLanes; ++j) {
      const std::size_t p = i + j;
      CAIRN_CIRCLE_STEP(j)
    }
  for (; i < n; ++i) {
    const std::size_t p = i;
    CAIRN_CIRCLE_STEP(0)
  }
  for (int k = 0; k < 9; ++k) {
    double sum = 0.0;
    for (std::size_t j = 0; j < kLanes; ++j) sum += acc[k][j];
    out[k] = sum;
  }
}
}  // namespace
#undef CAIRN_CIRCLE_STEP

#define CAIRN_NEAR(J)                                     \
  {                                                       \
    const double dx = x[p] - cx, dy = y[p] - cy;          \
    const double len = __builtin_sqrt(dx * dx + dy * dy); \
    const double dev = len - r;                           \
    const bool ok = dev <= band && -dev <= band;          \
    const double inv = ok && len > 0.0 ? 1.0 / len : 0.0; \
    acc[0][J] += dx * inv;                                \
    acc[1][J] += dy * inv;                                \
    acc[2][J] += ok ? 1.0 : 0.0;                          \
  }

namespace {
void nearCircleSumsPortable(const double* x, const double* y, std::size_t n, double cx, double cy,
                            double r, double band, double out[3]) {
  double acc[3][kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (std::size_t j = 0; j < kLanes; ++j) {
      const std::size_t p = i + j;
      CAIRN_NEAR(j)
    }
  for (; i < n; ++i) {
    const std::size_t p = i;
    CAIRN_NEAR(0)
  }
  for (int k = 0; k < 3; ++k) {
    double sum = 0.0;
    for (std::size_t j = 0; j < kLanes; ++j) sum += acc[k][j];
    out[k] = sum;
  }
}
}  // namespace
#undef CAIRN_NEAR

// AVX versions of the three circle kernels, the same sums as the portable loops above: lane j of
// kLanes (point i ≡ j mod kLanes, the tail in lane 0) receives the same terms in the same order,
// the lanes are added up in the same order. Lanes 0-3 and 4-7 are summed in two passes (nine
// accumulators each fit in registers). Terms that are zero in the portable loops (points not
// selected) are left out or added as +0, which does not change a lane's sum (a lane that starts
// at +0 never becomes -0 in round-to-nearest). Products with the constant Jacobian entry -1 are
// negations: Σ (-v) = -(Σ v) exactly, so they are summed as v and negated at the end.
namespace {

struct LaneSums {
  double v[9][kLanes];
};

__attribute__((target("avx"))) void kasaSumsAvx(const double* x, const double* y, std::size_t n,
                                                double mx, double my, double out[9]) {
  LaneSums acc;
  const std::size_t full = n / kLanes * kLanes;
  const __m256d vmx = _mm256_set1_pd(mx), vmy = _mm256_set1_pd(my);
  for (std::size_t half = 0; half < kLanes; half += 4) {
    __m256d sxx = _mm256_setzero_pd(), sxy = sxx, sx = sxx, syy = sxx, sy = sxx, sxs = sxx,
            sys = sxx, ss = sxx;
    for (std::size_t i = half; i < full; i += kLanes) {
      const __m256d dx = _mm256_sub_pd(_mm256_loadu_pd(x + i), vmx);
      const __m256d dy = _mm256_sub_pd(_mm256_loadu_pd(y + i), vmy);
      const __m256d xx = _mm256_mul_pd(dx, dx), yy = _mm256_mul_pd(dy, dy);
      const __m256d s = _mm256_add_pd(xx, yy);
      sxx = _mm256_add_pd(sxx, xx);
      sxy = _mm256_add_pd(sxy, _mm256_mul_pd(dx, dy));
      sx = _mm256_add_pd(sx, dx);
      syy = _mm256_add_pd(syy, yy);
      sy = _mm256_add_pd(sy, dy);
      sxs = _mm256_add_pd(sxs, _mm256_mul_pd(dx, s));
      sys = _mm256_add_pd(sys, _mm256_mul_pd(dy, s));
      ss = _mm256_add_pd(ss, s);
    }
    _mm256_storeu_pd(acc.v[0] + half, sxx);
    _mm256_storeu_pd(acc.v[1] + half, sxy);
    _mm256_storeu_pd(acc.v[2] + half, sx);
    _mm256_storeu_pd(acc.v[3] + half, syy);
    _mm256_storeu_pd(acc.v[4] + half, sy);
    _mm256_storeu_pd(acc.v[6] + half, sxs);
    _mm256_storeu_pd(acc.v[7] + half, sys);
    _mm256_storeu_pd(acc.v[8] + half, ss);
  }
  for (std::size_t j = 0; j < kLanes; ++j) acc.v[5][j] = static_cast<double>(full / kLanes);
  for (std::size_t i = full; i < n; ++i) {
    const double dx = x[i] - mx, dy = y[i] - my, s = dx * dx + dy * dy;
    acc.v[0][0] += dx * dx;
    acc.v[1][0] += dx * dy;
    acc.v[2][0] += dx;
    acc.v[3][0] += dy * dy;
    acc.v[4][0] += dy;
    acc.v[5][0] += 1.0;
    acc.v[6][0] += dx * s;
    acc.v[7][0] += dy * s;
    acc.v[8][0] += s;
  }
  for (int k = 0; k < 9; ++k) {
    double sum = 0.0;
    for (std::size_t j = 0; j < kLanes; ++j) sum += acc.v[k][j];
    out[k] = sum;
  }
}

// Portable: H02 = Σ jx·(-1), H12 = Σ jy·(-1), H22 = Σ 1, g2 = Σ (-1)·e over the selected points.
__attribute__((target("avx"))) void circleStepSumsAvx(const double* x, const double* y,
                                                      std::size_t n, double cx, double cy,
                                                      double r, double band, double out[9]) {
  LaneSums acc;
  const std::size_t full = n / kLanes * kLanes;
  const __m256d vcx = _mm256_set1_pd(cx), vcy = _mm256_set1_pd(cy), vr = _mm256_set1_pd(r);
  const __m256d vband = _mm256_set1_pd(band), tiny = _mm256_set1_pd(1e-9);
  const __m256d one = _mm256_set1_pd(1.0), sign = _mm256_set1_pd(-0.0);
  for (std::size_t half = 0; half < kLanes; half += 4) {
    __m256d sxx = _mm256_setzero_pd(), sxy = sxx, sx = sxx, syy = sxx, sy = sxx, cnt = sxx,
            sxe = sxx, sye = sxx, se = sxx;
    for (std::size_t i = half; i < full; i += kLanes) {
      const __m256d dx = _mm256_sub_pd(_mm256_loadu_pd(x + i), vcx);
      const __m256d dy = _mm256_sub_pd(_mm256_loadu_pd(y + i), vcy);
      const __m256d len =
          _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)));
      const __m256d dev = _mm256_sub_pd(len, vr);
      // len >= 1e-9 && dev <= band && -dev <= band (|dev| <= band: the same for every value).
      const __m256d ok =
          _mm256_and_pd(_mm256_cmp_pd(len, tiny, _CMP_GE_OQ),
                        _mm256_cmp_pd(_mm256_andnot_pd(sign, dev), vband, _CMP_LE_OQ));
      const __m256d inv = _mm256_and_pd(_mm256_div_pd(one, len), ok);
      const __m256d jx = _mm256_mul_pd(_mm256_xor_pd(dx, sign), inv);
      const __m256d jy = _mm256_mul_pd(_mm256_xor_pd(dy, sign), inv);
      const __m256d e = _mm256_and_pd(dev, ok);
      sxx = _mm256_add_pd(sxx, _mm256_mul_pd(jx, jx));
      sxy = _mm256_add_pd(sxy, _mm256_mul_pd(jx, jy));
      sx = _mm256_add_pd(sx, jx);
      syy = _mm256_add_pd(syy, _mm256_mul_pd(jy, jy));
      sy = _mm256_add_pd(sy, jy);
      cnt = _mm256_add_pd(cnt, _mm256_and_pd(one, ok));
      sxe = _mm256_add_pd(sxe, _mm256_mul_pd(jx, e));
      sye = _mm256_add_pd(sye, _mm256_mul_pd(jy, e));
      se = _mm256_add_pd(se, e);
    }
    _mm256_storeu_pd(acc.v[0] + half, sxx);
    _mm256_storeu_pd(acc.v[1] + half, sxy);
    _mm256_storeu_pd(acc.v[2] + half, sx);
    _mm256_storeu_pd(acc.v[3] + half, syy);
    _mm256_storeu_pd(acc.v[4] + half, sy);
    _mm256_storeu_pd(acc.v[5] + half, cnt);
    _mm256_storeu_pd(acc.v[6] + half, sxe);
    _mm256_storeu_pd(acc.v[7] + half, sye);
    _mm256_storeu_pd(acc.v[8] + half, se);
  }
  for (std::size_t i = full; i < n; ++i) {
    const double dx = x[i] - cx, dy = y[i] - cy;
    const double len = __builtin_sqrt(dx * dx + dy * dy);
    const double dev = len - r;
    if (!(len >= 1e-9 && dev <= band && -dev <= band)) continue;
    const double inv = 1.0 / len;
    const double jx = -dx * inv, jy = -dy * inv;
    acc.v[0][0] += jx * jx;
    acc.v[1][0] += jx * jy;
    acc.v[2][0] += jx;
    acc.v[3][0] += jy * jy;
    acc.v[4][0] += jy;
    acc.v[5][0] += 1.0;
    acc.v[6][0] += jx * dev;
    acc.v[7][0] += jy * dev;
    acc.v[8][0] += dev;
  }
  for (int k = 0; k < 9; ++k) {
    const bool negate = k == 2 || k == 4 || k == 8;
    double sum = 0.0;
    for (std::size_t j = 0; j < kLanes; ++j) sum += negate ? -acc.v[k][j] : acc.v[k][j];
    out[k] = sum;
  }
}

__attribute__((target("avx"))) void nearCircleSumsAvx(const double* x, const double* y,
                                                      std::size_t n, double cx, double cy,
                                                      double r, double band, double out[3]) {
  LaneSums acc;
  const std::size_t full = n / kLanes * kLanes;
  const __m256d vcx = _mm256_set1_pd(cx), vcy = _mm256_set1_pd(cy), vr = _mm256_set1_pd(r);
  const __m256d vband = _mm256_set1_pd(band), zero = _mm256_setzero_pd();
  const __m256d one = _mm256_set1_pd(1.0), sign = _mm256_set1_pd(-0.0);
  for (std::size_t half = 0; half < kLanes; half += 4) {
    __m256d sx = _mm256_setzero_pd(), sy = sx, cnt = sx;
    for (std::size_t i = half; i < full; i += kLanes) {
      const __m256d dx = _mm256_sub_pd(_mm256_loadu_pd(x + i), vcx);
      const __m256d dy = _mm256_sub_pd(_mm256_loadu_pd(y + i), vcy);
      const __m256d len =
          _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)));
      const __m256d dev = _mm256_sub_pd(len, vr);
      const __m256d ok = _mm256_cmp_pd(_mm256_andnot_pd(sign, dev), vband, _CMP_LE_OQ);
      const __m256d inv = _mm256_and_pd(_mm256_div_pd(one, len),
                                        _mm256_and_pd(ok, _mm256_cmp_pd(len, zero, _CMP_GT_OQ)));
      sx = _mm256_add_pd(sx, _mm256_mul_pd(dx, inv));
      sy = _mm256_add_pd(sy, _mm256_mul_pd(dy, inv));
      cnt = _mm256_add_pd(cnt, _mm256_and_pd(one, ok));
    }
    _mm256_storeu_pd(acc.v[0] + half, sx);
    _mm256_storeu_pd(acc.v[1] + half, sy);
    _mm256_storeu_pd(acc.v[2] + half, cnt);
  }
  for (std::size_t i = full; i < n; ++i) {
    const double dx = x[i] - cx, dy = y[i] - cy;
    const double len = __builtin_sqrt(dx * dx + dy * dy);
    const double dev = len - r;
    if (!(dev <= band && -dev <= band)) continue;
    const double inv = len > 0.0 ? 1.0 / len : 0.0;
    acc.v[0][0] += dx * inv;
    acc.v[1][0] += dy * inv;
    acc.v[2][0] += 1.0;
  }
  for (int k = 0; k < 3; ++k) {
    double sum = 0.0;
    for (std::size_t j = 0; j < kLanes; ++j) sum += acc.v[k][j];
    out[k] = sum;
  }
}

}  // namespace

void kasaSums(const double* x, const double* y, std::size_t n, double mx, double my,
              double out[9]) {
  (cpuHasAvx() ? kasaSumsAvx : kasaSumsPortable)(x, y, n, mx, my, out);
}

void circleStepSums(const double* x, const double* y, std::size_t n, double cx, double cy, double r,
                    double band, double out[9]) {
  (cpuHasAvx() ? circleStepSumsAvx : circleStepSumsPortable)(x, y, n, cx, cy, r, band, out);
}

void nearCircleSums(const double* x, const double* y, std::size_t n, double cx, double cy, double r,
                    double band, double out[3]) {
  (cpuHasAvx() ? nearCircleSumsAvx : nearCircleSumsPortable)(x, y, n, cx, cy, r, band, out);
}

// Intrinsics: GCC does not vectorize the selects "x < a ? x : a" without -ffinite-math-only, but
// minpd / maxpd compute exactly them. SSE2 (x86-64's baseline) or AVX, chosen at run time.
namespace {
void laneMinMaxSse2(const double* v, std::size_t n, double* lo, double* hi) {
  __m128d a[8], b[8];
  for (int j = 0; j < 8; ++j) a[j] = b[j] = _mm_loadu_pd(v + 2 * j);
  for (std::size_t i = kMinMaxLanes; i + kMinMaxLanes <= n; i += kMinMaxLanes)
    for (int j = 0; j < 8; ++j) {
      const __m128d x = _mm_loadu_pd(v + i + 2 * j);
      a[j] = _mm_min_pd(x, a[j]);  // x < a ? x : a
      b[j] = _mm_max_pd(x, b[j]);  // x > b ? x : b
    }
  for (int j = 0; j < 8; ++j) {
    _mm_storeu_pd(lo + 2 * j, a[j]);
    _mm_storeu_pd(hi + 2 * j, b[j]);
  }
}

__attribute__((target("avx"))) void laneMinMaxAvx(const double* v, std::size_t n, double* lo,
                                                  double* hi) {
  __m256d a[4], b[4];
  for (int j = 0; j < 4; ++j) a[j] = b[j] = _mm256_loadu_pd(v + 4 * j);
  for (std::size_t i = kMinMaxLanes; i + kMinMaxLanes <= n; i += kMinMaxLanes)
    for (int j = 0; j < 4; ++j) {
      const __m256d x = _mm256_loadu_pd(v + i + 4 * j);
      a[j] = _mm256_min_pd(x, a[j]);
      b[j] = _mm256_max_pd(x, b[j]);
    }
  for (int j = 0; j < 4; ++j) {
    _mm256_storeu_pd(lo + 4 * j, a[j]);
    _mm256_storeu_pd(hi + 4 * j, b[j]);
  }
}
}  // namespace

void laneMinMax(const double* v, std::size_t n, double lo[kMinMaxLanes], double hi[kMinMaxLanes]) {
  static_assert(kMinMaxLanes == 16, "eight registers of two lanes / four of four");
  static const auto whole = cpuHasAvx() ? laneMinMaxAvx : laneMinMaxSse2;
  whole(v, n, lo, hi);
  std::size_t i = (n / kMinMaxLanes) * kMinMaxLanes;
  for (std::size_t j = 0; i + j < n; ++j) {
    const double x = v[i + j];
    lo[j] = x < lo[j] ? x : lo[j];
    hi[j] = x > hi[j] ? x : hi[j];
  }
}

// Compactions: AVX2 moves the selected doubles of four to the front with one permutation (a table
// by the mask of the four), stores all four and advances by the number selected; the scalar loop
// writes every value and advances by the selection. Both give the same values in the same order.
namespace {
struct CompactTable {
  CompactTable() {
    for (int mask = 0; mask < 16; ++mask) {
      int k = 0;
      for (int e = 0; e < 4; ++e)
        if (mask & (1 << e)) {
          idx[mask][2 * k] = 2 * e;
          idx[mask][2 * k + 1] = 2 * e + 1;
          ++k;
        }
      for (; k < 4; ++k) idx[mask][2 * k] = idx[mask][2 * k + 1] = 0;
    }
  }
  alignas(32) int idx[16][8];
};
const CompactTable& compactTable() {
  static const CompactTable t;
  return t;
}

__attribute__((target("avx2"))) std::size_t compactPairsAvx2(const double* key, double lo,
                                                             double hi, const double* u,
                                                             const double* v, std::size_t n,
                                                             double* ou, double* ov) {
  const CompactTable& table = compactTable();
  const __m256d vlo = _mm256_set1_pd(lo), vhi = _mm256_set1_pd(hi);
  std::size_t m = 0, i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256d k = _mm256_loadu_pd(key + i);
    const int mask = _mm256_movemask_pd(_mm256_and_pd(_mm256_cmp_pd(k, vlo, _CMP_GE_OQ),
                                                      _mm256_cmp_pd(k, vhi, _CMP_LE_OQ)));
    const __m256i p = _mm256_load_si256(reinterpret_cast<const __m256i*>(table.idx[mask]));
    _mm256_storeu_pd(ou + m, _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(
                                 _mm256_castpd_si256(_mm256_loadu_pd(u + i)), p)));
    _mm256_storeu_pd(ov + m, _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(
                                 _mm256_castpd_si256(_mm256_loadu_pd(v + i)), p)));
    m += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(mask)));
  }
  for (; i < n; ++i) {
    ou[m] = u[i];
    ov[m] = v[i];
    m += key[i] >= lo && key[i] <= hi ? 1 : 0;
  }
  return m;
}

__attribute__((target("avx2"))) std::size_t capValuesAvx2(const double* t, const double* rho,
                                                          std::size_t n, double plane, double tau,
                                                          double r, double* out) {
  const CompactTable& table = compactTable();
  const __m256d vplane = _mm256_set1_pd(plane), vtau = _mm256_set1_pd(tau), vr = _mm256_set1_pd(r);
  const __m256d sign = _mm256_set1_pd(-0.0);
  std::size_t m = 0, i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256d ti = _mm256_loadu_pd(t + i);
    const __m256d d = _mm256_andnot_pd(sign, _mm256_sub_pd(ti, vplane));
    const __m256d room = _mm256_sub_pd(vr, _mm256_loadu_pd(rho + i));
    const int mask = _mm256_movemask_pd(
        _mm256_and_pd(_mm256_cmp_pd(d, vtau, _CMP_LT_OQ), _mm256_cmp_pd(d, room, _CMP_LT_OQ)));
    const __m256i p = _mm256_load_si256(reinterpret_cast<const __m256i*>(table.idx[mask]));
    _mm256_storeu_pd(out + m, _mm256_castsi256_pd(
                                  _mm256_permutevar8x32_epi32(_mm256_castpd_si256(ti), p)));
    m += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(mask)));
  }
  for (; i < n; ++i) {
    const double d = __builtin_fabs(t[i] - plane);
    out[m] = t[i];
    m += d < tau && d < r - rho[i] ? 1 : 0;
  }
  return m;
}
}  // namespace

std::size_t compactPairs(const double* key, double lo, double hi, const double* u, const double* v,
                         std::size_t n, double* ou, double* ov) {
  if (cpuHasAvx2()) return compactPairsAvx2(key, lo, hi, u, v, n, ou, ov);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ou[m] = u[i];
    ov[m] = v[i];
    m += key[i] >= lo && key[i] <= hi ? 1 : 0;
  }
  return m;
}

std::size_t capValues(const double* t, const double* rho, std::size_t n, double plane, double tau,
                      double r, double* out) {
  if (cpuHasAvx2()) return capValuesAvx2(t, rho, n, plane, tau, r, out);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = __builtin_fabs(t[i] - plane);
    out[m] = t[i];
    m += d < tau && d < r - rho[i] ? 1 : 0;
  }
  return m;
}

CAIRN_CLONES_AVX2 void boxFaceCodes(const double* p0, const double* p1, const double* p2,
                                    std::size_t n, const double mid[3], const double half[3],
                                    const double plane[3], const bool front[3], double tau,
                                    long long* code) {
  const double m0 = mid[0], m1 = mid[1], m2 = mid[2], h0 = half[0], h1 = half[1], h2 = half[2];
  const double l0 = plane[0], l1 = plane[1], l2 = plane[2];
  const long long f0 = front[0] ? 1 : 0, f1 = front[1] ? 1 : 0, f2 = front[2] ? 1 : 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d0 = __builtin_fabs(p0[i] - m0) - h0;
    const double d1 = __builtin_fabs(p1[i] - m1) - h1;
    const double d2 = __builtin_fabs(p2[i] - m2) - h2;
    const bool g1 = d1 > d0;
    const double best = g1 ? d1 : d0;
    const bool g2 = d2 > best;
    const long long k = g2 ? 2 : (g1 ? 1 : 0);
    const double x = g2 ? p2[i] : (g1 ? p1[i] : p0[i]);
    const double pl = g2 ? l2 : (g1 ? l1 : l0);
    const long long f = g2 ? f2 : (g1 ? f1 : f0);
    code[i] = f != 0 && __builtin_fabs(x - pl) < tau ? k : 3;
  }
}

namespace {
// F0, F1, F2: front[0..2] (the faces to fill), fixed per instantiation.
template <bool F0, bool F1, bool F2>
__attribute__((target("avx2"))) void boxFaceValuesAvx2(const double* p0, const double* p1,
                                                       const double* p2, std::size_t n,
                                                       const double mid[3], const double half[3],
                                                       const double plane[3], const bool front[3],
                                                       double tau, double* const face[3],
                                                       std::size_t count[3]) {
  const CompactTable& table = compactTable();
  const __m256d sign = _mm256_set1_pd(-0.0), vtau = _mm256_set1_pd(tau);
  const __m256d m0 = _mm256_set1_pd(mid[0]), m1 = _mm256_set1_pd(mid[1]),
                m2 = _mm256_set1_pd(mid[2]);
  const __m256d h0 = _mm256_set1_pd(half[0]), h1 = _mm256_set1_pd(half[1]),
                h2 = _mm256_set1_pd(half[2]);
  const __m256d l0 = _mm256_set1_pd(plane[0]), l1 = _mm256_set1_pd(plane[1]),
                l2 = _mm256_set1_pd(plane[2]);
  double *f0 = face[0], *f1 = face[1], *f2 = face[2];
  std::size_t c0 = 0, c1 = 0, c2 = 0;
  auto put = [&table](double* out, std::size_t* c, __m256d a, __m256d sel)
      __attribute__((target("avx2"))) {
    const int mask = _mm256_movemask_pd(sel);
    const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(table.idx[mask]));
    _mm256_storeu_pd(out + *c, _mm256_castsi256_pd(
                                   _mm256_permutevar8x32_epi32(_mm256_castpd_si256(a), perm)));
    *c += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(mask)));
  };
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256d a0 = _mm256_loadu_pd(p0 + i), a1 = _mm256_loadu_pd(p1 + i),
                  a2 = _mm256_loadu_pd(p2 + i);
    const __m256d d0 = _mm256_sub_pd(_mm256_andnot_pd(sign, _mm256_sub_pd(a0, m0)), h0);
    const __m256d d1 = _mm256_sub_pd(_mm256_andnot_pd(sign, _mm256_sub_pd(a1, m1)), h1);
    const __m256d d2 = _mm256_sub_pd(_mm256_andnot_pd(sign, _mm256_sub_pd(a2, m2)), h2);
    const __m256d g1 = _mm256_cmp_pd(d1, d0, _CMP_GT_OQ);
    const __m256d best = _mm256_blendv_pd(d0, d1, g1);
    const __m256d g2 = _mm256_cmp_pd(d2, best, _CMP_GT_OQ);
    if (F0) {
      const __m256d in = _mm256_cmp_pd(_mm256_andnot_pd(sign, _mm256_sub_pd(a0, l0)), vtau, _CMP_LT_OQ);
      put(f0, &c0, a0, _mm256_andnot_pd(g1, _mm256_andnot_pd(g2, in)));
    }
    if (F1) {
      const __m256d in = _mm256_cmp_pd(_mm256_andnot_pd(sign, _mm256_sub_pd(a1, l1)), vtau, _CMP_LT_OQ);
      put(f1, &c1, a1, _mm256_and_pd(g1, _mm256_andnot_pd(g2, in)));
    }
    if (F2) {
      const __m256d in = _mm256_cmp_pd(_mm256_andnot_pd(sign, _mm256_sub_pd(a2, l2)), vtau, _CMP_LT_OQ);
      put(f2, &c2, a2, _mm256_and_pd(g2, in));
    }
  }
  std::size_t c[3] = {c0, c1, c2};
  const double* p[3] = {p0, p1, p2};
  for (; i < n; ++i) {
    long long code;
    boxFaceCodes(p0 + i, p1 + i, p2 + i, 1, mid, half, plane, front, tau, &code);
    if (code < 3) face[code][c[code]++] = p[code][i];
  }
  for (int k = 0; k < 3; ++k) count[k] = c[k];
}
}  // namespace

void boxFaceValues(const double* p0, const double* p1, const double* p2, std::size_t n,
                   const double mid[3], const double half[3], const double plane[3],
                   const bool front[3], double tau, double* const face[3], std::size_t count[3]) {
  if (cpuHasAvx2()) {
    using Fn = void (*)(const double*, const double*, const double*, std::size_t, const double*,
                        const double*, const double*, const bool*, double, double* const*,
                        std::size_t*);
    static const Fn by_front[8] = {
        boxFaceValuesAvx2<false, false, false>, boxFaceValuesAvx2<true, false, false>,
        boxFaceValuesAvx2<false, true, false>,  boxFaceValuesAvx2<true, true, false>,
        boxFaceValuesAvx2<false, false, true>,  boxFaceValuesAvx2<true, false, true>,
        boxFaceValuesAvx2<false, true, true>,   boxFaceValuesAvx2<true, true, true>};
    const int which = (front[0] ? 1 : 0) | (front[1] ? 2 : 0) | (front[2] ? 4 : 0);
    return by_front[which](p0, p1, p2, n, mid, half, plane, front, tau, face, count);
  }
  const double* p[3] = {p0, p1, p2};
  std::size_t c[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    long long code;
    boxFaceCodes(p0 + i, p1 + i, p2 + i, 1, mid, half, plane, front, tau, &code);
    if (code < 3) face[code][c[code]++] = p[code][i];
  }
  for (int k = 0; k < 3; ++k) count[k] = c[k];
}

CAIRN_CLONES_AVX2 void boxFaceCounts(const double* xyz, std::size_t n, const double Rt[9],
                                     const double c[3], const double h[3], const double plane[3],
                                     const bool front[3], double tau, long long counts[3]) {
  const double r00 = Rt[0], r01 = Rt[1], r02 = Rt[2], r10 = Rt[3], r11 = Rt[4], r12 = Rt[5],
               r20 = Rt[6], r21 = Rt[7], r22 = Rt[8];
  const double cx = c[0], cy = c[1], cz = c[2], h0 = h[0], h1 = h[1], h2 = h[2];
  const double l0 = plane[0], l1 = plane[1], l2 = plane[2];
  const long long f0 = front[0] ? 1 : 0, f1 = front[1] ? 1 : 0, f2 = front[2] ? 1 : 0;
  long long n0 = 0, n1 = 0, n2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w0 = xyz[3 * i] - cx, w1 = xyz[3 * i + 1] - cy, w2 = xyz[3 * i + 2] - cz;
    const double q0 = (r00 * w0 + r01 * w1) + r02 * w2;
    const double q1 = (r10 * w0 + r11 * w1) + r12 * w2;
    const double q2 = (r20 * w0 + r21 * w1) + r22 * w2;
    const double a0 = __builtin_fabs(q0) - h0, a1 = __builtin_fabs(q1) - h1,
                 a2 = __builtin_fabs(q2) - h2;
    const bool g1 = a1 > a0;
    const double best = g1 ? a1 : a0;
    const bool g2 = a2 > best;
    const bool k0 = !g1 && !g2, k1 = g1 && !g2;
    // Within the inlier band of each camera-facing face's plane; a point within the bands of
    // two of them (along their common edge) is evidence of neither.
    const bool b0 = f0 != 0 && __builtin_fabs(q0 - l0) < tau;
    const bool b1 = f1 != 0 && __builtin_fabs(q1 - l1) < tau;
    const bool b2 = f2 != 0 && __builtin_fabs(q2 - l2) < tau;
    n0 += k0 && b0 && !b1 && !b2 ? 1 : 0;
    n1 += k1 && b1 && !b0 && !b2 ? 1 : 0;
    n2 += g2 && b2 && !b0 && !b1 ? 1 : 0;
  }
  counts[0] = n0;
  counts[1] = n1;
  counts[2] = n2;
}

CAIRN_CLONES_AVX2 bool anyOutside(const double* v, std::size_t n, double lo, double hi) {
  long any = 0;
  for (std::size_t i = 0; i < n; ++i) any |= (v[i] < lo ? 1L : 0L) | (v[i] > hi ? 1L : 0L);
  return any != 0;
}

CAIRN_CLONES_AVX2 void projectPoints(const double* x, const double* y, const double* z,
                                     std::size_t n, double ax, double ay, double az, double* out) {
  for (std::size_t i = 0; i < n; ++i) out[i] = ax * x[i] + ay * y[i] + az * z[i];
}

namespace {
__attribute__((target("avx"))) void projectPoints3Avx(const double* x, const double* y,
                                                      const double* z, std::size_t n,
                                                      const double a[3][3], double* const out[3]) {
  __m256d ax[3], ay[3], az[3];
  for (int k = 0; k < 3; ++k) {
    ax[k] = _mm256_set1_pd(a[k][0]);
    ay[k] = _mm256_set1_pd(a[k][1]);
    az[k] = _mm256_set1_pd(a[k][2]);
  }
  double *o0 = out[0], *o1 = out[1], *o2 = out[2];
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m256d vx = _mm256_loadu_pd(x + i), vy = _mm256_loadu_pd(y + i),
                  vz = _mm256_loadu_pd(z + i);
    // (ax x + ay y) + az z, as projectPoints.
    _mm256_storeu_pd(o0 + i, _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(ax[0], vx),
                                                         _mm256_mul_pd(ay[0], vy)),
                                           _mm256_mul_pd(az[0], vz)));
    _mm256_storeu_pd(o1 + i, _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(ax[1], vx),
                                                         _mm256_mul_pd(ay[1], vy)),
                                           _mm256_mul_pd(az[1], vz)));
    _mm256_storeu_pd(o2 + i, _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(ax[2], vx),
                                                         _mm256_mul_pd(ay[2], vy)),
                                           _mm256_mul_pd(az[2], vz)));
  }
  for (; i < n; ++i)
    for (int k = 0; k < 3; ++k) out[k][i] = a[k][0] * x[i] + a[k][1] * y[i] + a[k][2] * z[i];
}
}  // namespace

void projectPoints3(const double* x, const double* y, const double* z, std::size_t n,
                    const double a[3][3], double* const out[3]) {
  if (cpuHasAvx()) return projectPoints3Avx(x, y, z, n, a, out);
  for (int k = 0; k < 3; ++k) projectPoints(x, y, z, n, a[k][0], a[k][1], a[k][2], out[k]);
}

CAIRN_CLONES_AVX2 void axialCoordinates(const double* x, const double* y, const double* z,
                                        std::size_t n, const double a[3], const double c[3],
                                        double* t, double* rho) {
  const double ax = a[0], ay = a[1], az = a[2], cx = c[0], cy = c[1], cz = c[2];
  for (std::size_t i = 0; i < n; ++i) {
    const double wx = x[i] - cx, wy = y[i] - cy, wz = z[i] - cz;
    const double ta = wx * ax + wy * ay + wz * az;
    const double s = wx * wx + wy * wy + wz * wz - ta * ta;
    t[i] = ta;
    rho[i] = __builtin_sqrt(s > 0.0 ? s : 0.0);
  }
}

#define CAIRN_SPHERE_STEP(J)                                        \
  {                                                                 \
    const double dx = x[p] - cx, dy = y[p] - cy, dz = z[p] - cz;    \
    const double len = __builtin_sqrt(dx * dx + dy * dy + dz * dz); \
    const bool ok = len >= 1e-9;                                    \
    const double inv = ok ? 1.0 / len : 0.0;                        \
    const double j0 = -dx * inv, j1 = -dy * inv, j2 = -dz * inv;    \
    const double j3 = ok ? -1.0 : 0.0, e = ok ? len - r : 0.0;      \
    acc[0][J] += j0 * j0;                                           \
    acc[1][J] += j0 * j1;                                           \
    acc[2][J] += j0 * j2;                                           \
    acc[3][J] += j0 * j3;                                           \
    acc[4][J] += j1 * j1;                                           \
    acc[5][J] += j1 * j2;                                           \
    acc[6][J] += j1 * j3;                                           \
    acc[7][J] += j2 * j2;                                           \
    acc[8][J] += j2 * j3;                                           \
    acc[9][J] += j3 * j3;                                           \
    acc[10][J] += j0 * e;                                           \
    acc[11][J] += j1 * e;                                           \
    acc[12][J] += j2 * e;                                           \
    acc[13][J] += j3 * e;                                           \
  }

CAIRN_CLONES_AVX2 void sphereStepSums(const double* x, const double* y, const double* z,
                                      std::size_t n, double cx, double cy, double cz, double r,
                                      double out[14]) {
  double acc[14][kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (std::size_t j = 0; j < kLanes; ++j) {
      const std::size_t p = i + j;
      CAIRN_SPHERE_STEP(j)
    }
  for (; i < n; ++i) {
    const std::size_t p = i;
    CAIRN_SPHERE_STEP(0)
  }
  for (int k = 0; k < 14; ++k) {
    double sum = 0.0;
    for (std::size_t j = 0; j < kLanes; ++j) sum += acc[k][j];
    out[k] = sum;
  }
}
#undef CAIRN_SPHERE_STEP

}  // namespace cairn::perception::detail
