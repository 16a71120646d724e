#include "minimal_fits.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "fit_kernels.h"
#include "selection.h"

namespace cairn::perception::detail {
namespace {

// The first n values of a buffer (the scratch buffers only grow: no refill of their tails).
template <typename T>
struct Span {
  T* p;
  std::size_t n;
  std::size_t size() const { return n; }
  T* data() const { return p; }
  T* begin() const { return p; }
  T* end() const { return p + n; }
  T& operator[](std::size_t i) const { return p[i]; }
};
using Values = Span<double>;
using ConstValues = Span<const double>;

// Makes v hold at least n values (growing only).
void reserveValues(std::vector<double>& v, std::size_t n) {
  if (v.size() < n) v.resize(n);
}

// Value at fraction f (0..1) of v (reordered): the k-th smallest, k = floor(f (n - 1)).
double quantile(Values v, double f) {
  const std::size_t k = static_cast<std::size_t>(std::floor(f * static_cast<double>(v.size() - 1)));
  return kthSmallest(v.data(), v.size(), k);
}

double median(Values v) { return quantile(v, 0.5); }

// Largest trim count k handled without allocation by trimmedRange.
constexpr std::size_t kSmallTrim = 32;

// The values at fractions `trim` and 1 - `trim` of v (the k-th smallest and largest, k =
// floor(trim (n - 1))) without reordering v: one pass with two heaps of k + 1 values.
void trimmedRange(ConstValues v, double trim, double* lo, double* hi) {
  const std::size_t k =
      static_cast<std::size_t>(std::floor(trim * static_cast<double>(v.size() - 1)));
  if (k == 0) {
    const auto mm = std::minmax_element(v.begin(), v.end());
    *lo = *mm.first;
    *hi = *mm.second;
    return;
  }
  if (k < kMinMaxLanes / 2 && v.size() >= 4 * kMinMaxLanes) {
    // The lanes' minima are k + 1 or more distinct values of v, so the (k+1)-th smallest value
    // is at most the (k+1)-th smallest lane minimum t: it is the (k+1)-th smallest of the values
    // <= t, which lie only in the lanes whose minimum is <= t (usually k + 1 of the lanes).
    // Likewise for the largest. The result is the same value as a full selection's.
    double lane_lo[kMinMaxLanes], lane_hi[kMinMaxLanes];
    laneMinMax(v.data(), v.size(), lane_lo, lane_hi);
    double sorted_lo[kMinMaxLanes], sorted_hi[kMinMaxLanes];
    std::copy(lane_lo, lane_lo + kMinMaxLanes, sorted_lo);
    std::copy(lane_hi, lane_hi + kMinMaxLanes, sorted_hi);
    std::nth_element(sorted_lo, sorted_lo + k, sorted_lo + kMinMaxLanes);
    std::nth_element(sorted_hi, sorted_hi + (kMinMaxLanes - 1 - k), sorted_hi + kMinMaxLanes);
    const double t_lo = sorted_lo[k], t_hi = sorted_hi[kMinMaxLanes - 1 - k];
    constexpr std::size_t kMaxCandidates = 256;
    double small[kMaxCandidates], large[kMaxCandidates];
    std::size_t ns = 0, nl = 0;
    bool overflow = false;
    for (std::size_t j = 0; j < kMinMaxLanes && !overflow; ++j) {
      if (lane_lo[j] <= t_lo)
        for (std::size_t i = j; i < v.size(); i += kMinMaxLanes)
          if (v[i] <= t_lo) {
            if (ns == kMaxCandidates) {
              overflow = true;
              break;
            }
            small[ns++] = v[i];
          }
      if (lane_hi[j] >= t_hi)
        for (std::size_t i = j; i < v.size(); i += kMinMaxLanes)
          if (v[i] >= t_hi) {
            if (nl == kMaxCandidates) {
              overflow = true;
              break;
            }
            large[nl++] = v[i];
          }
    }
    if (!overflow) {
      std::nth_element(small, small + k, small + ns);
      std::nth_element(large, large + k, large + nl, std::greater<double>());
      *lo = small[k];
      *hi = large[k];
      return;
    }
  }
  if (k < kSmallTrim) {
    // The k + 1 smallest (ascending) and largest (descending) values in two small sorted arrays;
    // a value enters only when it beats the current (k+1)-th, which is rare after the start.
    double small[kSmallTrim], large[kSmallTrim];
    const std::size_t m = k + 1;
    std::copy(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), small);
    std::sort(small, small + m);
    std::reverse_copy(small, small + m, large);
    // In blocks: a vectorized test skips the blocks in which no value enters (the same result
    // as visiting every value).
    constexpr std::size_t kBlock = 64;
    for (std::size_t b = m; b < v.size(); b += kBlock) {
      const std::size_t end = std::min(v.size(), b + kBlock);
      if (!anyOutside(v.data() + b, end - b, small[k], large[k])) continue;
      for (std::size_t i = b; i < end; ++i) {
        const double x = v[i];
        if (x < small[k]) {
          std::size_t j = k;
          for (; j > 0 && small[j - 1] > x; --j) small[j] = small[j - 1];
          small[j] = x;
        }
        if (x > large[k]) {
          std::size_t j = k;
          for (; j > 0 && large[j - 1] < x; --j) large[j] = large[j - 1];
          large[j] = x;
        }
      }
    }
    *lo = small[k];
    *hi = large[k];
    return;
  }
  std::vector<double> small(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k + 1));
  std::vector<double> large = small;
  std::make_heap(small.begin(), small.end());                          // max-heap: k+1 smallest
  std::make_heap(large.begin(), large.end(), std::greater<double>());  // min-heap: k+1 largest
  for (std::size_t i = k + 1; i < v.size(); ++i) {
    const double x = v[i];
    if (x < small.front()) {
      std::pop_heap(small.begin(), small.end());
      small.back() = x;
      std::push_heap(small.begin(), small.end());
    }
    if (x > large.front()) {
      std::pop_heap(large.begin(), large.end(), std::greater<double>());
      large.back() = x;
      std::push_heap(large.begin(), large.end(), std::greater<double>());
    }
  }
  *lo = small.front();
  *hi = large.front();
}

// Buffers of the fits, one set per thread, reused across calls (no allocation per hypothesis).
// Each function takes references once (a thread_local in a shared library costs a call per
// access).
struct Scratch {
  std::vector<double> x, y, z;                       // the points by coordinate (see coordinates)
  std::vector<double> all_t, all_rho;                // axialRange, all points
  std::vector<double> axial_t, rho, cap_lo, cap_hi;  // axialRange
  std::vector<double> circle_t, qx, qy, qz;          // fitCircle, refineSphere
  std::vector<double> proj[3], face[3];              // fitBox
  std::vector<double> along_n, along_u;              // uprightFaceNormal
};

// Not inlined: a thread_local with a constructor costs a call each time its address is taken.
__attribute__((noinline)) Scratch& threadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

// The context's points by coordinate: its arrays, or a copy in `s`.
struct Coordinates {
  const double *x, *y, *z;
};
Coordinates coordinates(const FitContext& ctx, Scratch& s) {
  if (ctx.x && ctx.y && ctx.z) return {ctx.x, ctx.y, ctx.z};
  const std::vector<Eigen::Vector3d>& pts = *ctx.points;
  s.x.resize(pts.size());
  s.y.resize(pts.size());
  s.z.resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    s.x[i] = pts[i].x();
    s.y[i] = pts[i].y();
    s.z[i] = pts[i].z();
  }
  return {s.x.data(), s.y.data(), s.z.data()};
}

// A circle / sphere refinement uses every ⌊n / kMaxCirclePoints⌋-th of n points: all of them
// up to 511, then 256 to 511.
constexpr std::size_t kMaxCirclePoints = 256;

// Minimum number of points that make a face "observed".
std::size_t facePointThreshold(std::size_t n) {
  return std::max<std::size_t>(4, static_cast<std::size_t>(std::ceil(0.015 * n)));
}

// A unit vector perpendicular to a.
Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& a) {
  const Eigen::Vector3d other =
      std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return a.cross(other).normalized();
}

// Whether unit-free directions (dx, dy) spread over at least the arc `arc` (rad): the length of
// their mean unit vector must not exceed that of directions spread evenly over such an arc,
// sin(arc / 2) / (arc / 2). (Directions concentrated in a narrower arc have a longer mean.)
// `sum`: the sum of the `count` directions' unit vectors.
bool spansArc(const Eigen::Vector2d& sum, double count, double arc) {
  const double mean_length = sum.norm() / count;
  return mean_length <= std::sin(0.5 * arc) / (0.5 * arc);
}

// Axial range [lo, hi] of the points within radius r (+ τ) of the line (c0, a); caps towards
// the camera with points on them at the median of those points. False with fewer than 3 points.
bool axialRange(const Eigen::Vector3d& a, const Eigen::Vector3d& c0, double r,
                const FitContext& ctx, double* lo_out, double* hi_out) {
  const std::vector<Eigen::Vector3d>& pts = *ctx.points;
  Scratch& scratch = threadScratch();
  std::vector<double>&t = scratch.axial_t, &rho = scratch.rho, &cap_lo = scratch.cap_lo,
  &cap_hi = scratch.cap_hi;
  const std::size_t n = pts.size();
  const Coordinates xyz = coordinates(ctx, scratch);
  scratch.all_t.resize(n);
  scratch.all_rho.resize(n);
  const double a3[3] = {a.x(), a.y(), a.z()}, c3[3] = {c0.x(), c0.y(), c0.z()};
  axialCoordinates(xyz.x, xyz.y, xyz.z, n, a3, c3, scratch.all_t.data(), scratch.all_rho.data());
  const double max_rho = r + ctx.inlier_threshold;
  reserveValues(t, n + 4);
  reserveValues(rho, n + 4);
  // rho is never NaN (see axialCoordinates): rho >= -inf && rho <= max_rho is rho <= max_rho.
  const std::size_t m =
      compactPairs(scratch.all_rho.data(), -std::numeric_limits<double>::infinity(), max_rho,
                   scratch.all_t.data(), scratch.all_rho.data(), n, t.data(), rho.data());
  if (m < 3) return false;
  double lo, hi;
  trimmedRange({t.data(), m}, ctx.trim, &lo, &hi);
  const double t_camera = -a.dot(c0);
  std::size_t n_hi = 0, n_lo = 0;  // cap points in cap_hi, cap_lo
  // Points on the cap towards the camera (at most one of the caps faces it: lo <= hi).
  if (t_camera > hi) {
    reserveValues(cap_hi, m + 4);
    n_hi = capValues(t.data(), rho.data(), m, hi, ctx.inlier_threshold, r, cap_hi.data());
  } else if (t_camera < lo) {
    reserveValues(cap_lo, m + 4);
    n_lo = capValues(t.data(), rho.data(), m, lo, ctx.inlier_threshold, r, cap_lo.data());
  }
  const std::size_t min_face = facePointThreshold(pts.size());
  if (n_hi >= min_face) hi = median({cap_hi.data(), n_hi});
  if (n_lo >= min_face) lo = median({cap_lo.data(), n_lo});
  *lo_out = lo;
  *hi_out = hi;
  return true;
}

// The circle (centre c0 ⊥ a, radius r) of a cylinder with axis a fitted to the object's points:
// an algebraic (Kasa) fit of the points projected onto the plane ⊥ a, then Gauss-Newton on the
// points near that circle. Points near a cap towards the camera are left out (they fill the
// disc). False when there are too few points or the result is unusable.
bool fitCircle(const Eigen::Vector3d& a, const FitContext& ctx, Eigen::Vector3d* c0, double* r) {
  const std::vector<Eigen::Vector3d>& pts = *ctx.points;
  const Eigen::Vector3d b1 = anyPerpendicular(a);
  const Eigen::Vector3d b2 = a.cross(b1);
  // Axial coordinates measured from the origin (the camera) along a: caps towards the camera are
  // the low end when the points lie at positive t.
  Scratch& scratch = threadScratch();
  std::vector<double>&t = scratch.circle_t, &qx = scratch.qx, &qy = scratch.qy;
  // Every ⌊n / kMaxCirclePoints⌋-th point (evenly spread, fewer than 2 kMaxCirclePoints): plenty
  // for a circle.
  const std::size_t stride = std::max<std::size_t>(1, pts.size() / kMaxCirclePoints);
  t.resize(pts.size());
  std::vector<double>&px = scratch.proj[0], &py = scratch.proj[1];
  {
    const Coordinates xyz = coordinates(ctx, scratch);
    if (stride == 1) {  // all points: b1·p and b2·p too (the same sums as Eigen's dot)
      px.resize(pts.size());
      py.resize(pts.size());
      const double dirs[3][3] = {{a.x(), a.y(), a.z()}, {b1.x(), b1.y(), b1.z()},
                                 {b2.x(), b2.y(), b2.z()}};
      double* const out[3] = {t.data(), px.data(), py.data()};
      projectPoints3(xyz.x, xyz.y, xyz.z, pts.size(), dirs, out);
    } else {
      projectPoints(xyz.x, xyz.y, xyz.z, pts.size(), a.x(), a.y(), a.z(), t.data());
    }
  }
  double lo, hi;
  trimmedRange({t.data(), t.size()}, ctx.trim, &lo, &hi);
  // The camera is at t = 0: the cap at lo faces it when lo > 0, the one at hi when hi < 0.
  const double keep_lo = lo > 0.0 ? lo + ctx.inlier_threshold : -1e300;
  const double keep_hi = hi < 0.0 ? hi - ctx.inlier_threshold : 1e300;
  qx.resize(pts.size() / stride + 4);
  qy.resize(pts.size() / stride + 4);
  std::size_t nq = 0;
  if (stride == 1) {
    nq = compactPairs(t.data(), keep_lo, keep_hi, px.data(), py.data(), pts.size(), qx.data(),
                      qy.data());
  } else {
    for (std::size_t i = 0; i < pts.size(); i += stride)
      if (t[i] >= keep_lo && t[i] <= keep_hi) {
        qx[nq] = b1.dot(pts[i]);
        qy[nq] = b2.dot(pts[i]);
        ++nq;
      }
  }
  if (nq < 6) return false;
  // Kasa: x² + y² + D x + E y + F = 0 in least squares (centred for conditioning).
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < nq; ++i) m += Eigen::Vector2d(qx[i], qy[i]);
  m /= static_cast<double>(nq);
  double k[9];
  kasaSums(qx.data(), qy.data(), nq, m.x(), m.y(), k);
  Eigen::Matrix3d A;
  A << k[0], k[1], k[2], k[1], k[3], k[4], k[2], k[4], k[5];
  const Eigen::Vector3d rhs(-k[6], -k[7], -k[8]);
  const Eigen::Vector3d def = A.ldlt().solve(rhs);
  if (!def.allFinite()) return false;
  Eigen::Vector2d c = m - 0.5 * def.head<2>();
  double radius2 = 0.25 * def.head<2>().squaredNorm() - def[2];
  if (!(radius2 > 0.0)) return false;
  double radius = std::sqrt(radius2);
  if (radius > 2.0 * ctx.max_radius) return false;
  // Gauss-Newton on the points near the circle.
  for (int iter = 0; iter < 3; ++iter) {
    const double band = std::max(ctx.inlier_threshold, 0.2 * radius);
    double h[9];
    circleStepSums(qx.data(), qy.data(), nq, c.x(), c.y(), radius, band, h);
    if (h[5] < 6.0) return false;
    Eigen::Matrix3d H;
    H << h[0], h[1], h[2], h[1], h[3], h[4], h[2], h[4], h[5];
    const Eigen::Vector3d g(h[6], h[7], h[8]);
    const Eigen::Vector3d step = H.ldlt().solve(-g);
    if (!step.allFinite()) return false;
    c += step.head<2>();
    radius += step[2];
    if (step.norm() < 1e-6) break;
  }
  if (!(radius >= ctx.min_radius && radius <= ctx.max_radius)) return false;
  // The side must show its curvature: the points near the circle must cover an arc of at least
  // kMinCylinderArc (trimmed), or a flat face would pass for a slice of a huge cylinder.
  const double band = std::max(ctx.inlier_threshold, 0.2 * radius);
  double near[3];
  nearCircleSums(qx.data(), qy.data(), nq, c.x(), c.y(), radius, band, near);
  if (near[2] < 6.0 || !spansArc(Eigen::Vector2d(near[0], near[1]), near[2], kMinCylinderArc))
    return false;
  *c0 = c.x() * b1 + c.y() * b2;
  *r = radius;
  return true;
}

// The cylinder with axis a fitted to the object's points: circle, then height.
// Whether a sample point cannot be explained by any cylinder on the circle (c0 ⊥ a, radius r):
// it is off the side (| rho - r | >= tol) and outside the caps' discs (rho >= r + tol), tol =
// 0.25 r + τ as in fitCylinders, with a nanometre to spare for the rounding of rho measured from
// c0 instead of from the cylinder's centre. fitCylinders would drop such a candidate: it is
// dropped before its height is computed.
bool unexplainable(const OrientedPoint& o, const Eigen::Vector3d& a, const Eigen::Vector3d& c0,
                   double r, double tau) {
  const double tol = 0.25 * r + tau + 1e-9;
  const Eigen::Vector3d w = o.p - c0;
  const double rho = (w - w.dot(a) * a).norm();
  return std::abs(rho - r) >= tol && rho >= r + tol;
}

std::optional<Cylinder> completeCylinder(const Eigen::Vector3d& a, const FitContext& ctx,
                                         const MinimalSample& sample) {
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero();
  double r = 0.0, lo = 0.0, hi = 0.0;
  if (!fitCircle(a, ctx, &c0, &r)) return std::nullopt;
  for (const OrientedPoint& o : sample)
    if (unexplainable(o, a, c0, r, ctx.inlier_threshold)) return std::nullopt;
  if (!axialRange(a, c0, r, ctx, &lo, &hi)) return std::nullopt;
  if (hi - lo < ctx.min_size) {
    const double mid = 0.5 * (lo + hi);
    lo = mid - 0.5 * ctx.min_size;
    hi = mid + 0.5 * ctx.min_size;
  }
  Cylinder cyl;
  cyl.axis = a;
  cyl.center = c0 + 0.5 * (lo + hi) * a;
  cyl.radius = r;
  cyl.height = hi - lo;
  if (!cyl.center.allFinite()) return std::nullopt;
  return cyl;
}

// Gauss-Newton refinement of a sphere on the points near its surface (every
// ⌊n / kMaxCirclePoints⌋-th point, evenly spread).
bool refineSphere(const std::vector<Eigen::Vector3d>& pts, const FitContext& ctx,
                  Eigen::Vector3d* center, double* r) {
  Eigen::Vector3d c = *center;
  double radius = *r;
  const double band = std::max(ctx.inlier_threshold, 0.2 * radius);
  const std::size_t stride = std::max<std::size_t>(1, pts.size() / kMaxCirclePoints);
  Scratch& scratch = threadScratch();
  std::vector<double>&qx = scratch.qx, &qy = scratch.qy, &qz = scratch.qz;
  qx.resize(pts.size() / stride + 1);
  qy.resize(pts.size() / stride + 1);
  qz.resize(pts.size() / stride + 1);
  std::size_t nq = 0;
  for (std::size_t i = 0; i < pts.size(); i += stride)
    if (std::abs((pts[i] - c).norm() - radius) < band) {
      qx[nq] = pts[i].x();
      qy[nq] = pts[i].y();
      qz[nq] = pts[i].z();
      ++nq;
    }
  if (nq < 6) return true;
  for (int iter = 0; iter < 3; ++iter) {
    double s[14];
    sphereStepSums(qx.data(), qy.data(), qz.data(), nq, c.x(), c.y(), c.z(), radius, s);
    Eigen::Matrix4d H;
    H << s[0], s[1], s[2], s[3], s[1], s[4], s[5], s[6], s[2], s[5], s[7], s[8], s[3], s[6], s[8],
        s[9];
    const Eigen::Vector4d g(s[10], s[11], s[12], s[13]);
    const Eigen::Vector4d step = H.ldlt().solve(-g);
    if (!step.allFinite()) return false;
    c += step.head<3>();
    radius += step[3];
    if (step.norm() < 1e-6) break;
  }
  if (!(radius >= ctx.min_radius && radius <= ctx.max_radius)) return false;
  *center = c;
  *r = radius;
  return true;
}

}  // namespace

const char* toString(Degeneracy d) {
  switch (d) {
    case Degeneracy::kNone:
      return "none";
    case Degeneracy::kTooClose:
      return "points too close";
    case Degeneracy::kCollinear:
      return "points collinear";
    case Degeneracy::kParallelNormals:
      return "normals parallel";
  }
  return "?";
}

Degeneracy sampleDegeneracy(const MinimalSample& s, double min_separation) {
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if ((s[i].p - s[j].p).norm() < min_separation) return Degeneracy::kTooClose;
  const Eigen::Vector3d e1 = s[1].p - s[0].p, e2 = s[2].p - s[0].p;
  if (e1.cross(e2).norm() < 0.05 * e1.norm() * e2.norm()) return Degeneracy::kCollinear;
  const double kParallel = 0.985;  // cos 10 degrees
  if (std::abs(s[0].n.dot(s[1].n)) > kParallel && std::abs(s[0].n.dot(s[2].n)) > kParallel &&
      std::abs(s[1].n.dot(s[2].n)) > kParallel)
    return Degeneracy::kParallelNormals;
  return Degeneracy::kNone;
}

// The in-plane axis of a box of which one vertical face (normal a1) is seen: `up` (in the
// face's plane) for a box standing on the table, or the side of the points' minimum-area
// rectangle in that plane for a board leaning in it (against a neighbour), whose face shows
// tilted. The tilted axis is taken only when its rectangle is tighter than the upright one by
// more than a band of half the inlier threshold along its perimeter (what noise and mixed pixels
// at the edges add); otherwise `up` is kept, so a standing box is not turned by an occluder's
// slanted outline. Rectangles of every ⌊n / 256⌋-th point (the convex hull, rotating calipers).
Eigen::Vector3d faceInPlaneAxis(const Eigen::Vector3d& a1, const Eigen::Vector3d& up_in_plane,
                                const std::vector<Eigen::Vector3d>& pts, double tau) {
  const Eigen::Vector3d u = up_in_plane, w = a1.cross(u).normalized();
  const std::size_t stride = std::max<std::size_t>(1, pts.size() / 256);
  std::vector<Eigen::Vector2d> q;
  q.reserve(pts.size() / stride + 1);
  for (std::size_t i = 0; i < pts.size(); i += stride) q.emplace_back(pts[i].dot(w), pts[i].dot(u));
  if (q.size() < 8) return u;
  // Convex hull (monotone chain).
  std::sort(q.begin(), q.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> hull(2 * q.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
    hull[k++] = q[i];
  }
  for (std::size_t i = q.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
    hull[k++] = q[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  if (hull.size() < 3) return u;
  // The rectangle of the hull along direction d (unit, in (w, u) coordinates): area, perimeter.
  const auto rectangle = [&](const Eigen::Vector2d& d, double* perimeter) {
    const Eigen::Vector2d e(-d.y(), d.x());
    double lo_d = 1e300, hi_d = -1e300, lo_e = 1e300, hi_e = -1e300;
    for (const Eigen::Vector2d& h : hull) {
      lo_d = std::min(lo_d, h.dot(d));
      hi_d = std::max(hi_d, h.dot(d));
      lo_e = std::min(lo_e, h.dot(e));
      hi_e = std::max(hi_e, h.dot(e));
    }
    *perimeter = 2.0 * ((hi_d - lo_d) + (hi_e - lo_e));
    return (hi_d - lo_d) * (hi_e - lo_e);
  };
  double perimeter_up = 0.0;
  const double area_up = rectangle(Eigen::Vector2d(0.0, 1.0), &perimeter_up);
  double best_area = area_up, best_perimeter = perimeter_up;
  Eigen::Vector2d best(0.0, 1.0);
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d edge = hull[(i + 1) % hull.size()] - hull[i];
    if (edge.norm() < 1e-9) continue;
    Eigen::Vector2d d = edge.normalized();
    // The side nearer to up (the rectangle is the same for d and its perpendicular).
    if (std::abs(d.x()) > std::abs(d.y())) d = Eigen::Vector2d(-d.y(), d.x());
    if (d.y() < 0.0) d = -d;
    double perimeter = 0.0;
    const double area = rectangle(d, &perimeter);
    if (area < best_area) best_area = area, best_perimeter = perimeter, best = d;
  }
  if (area_up - best_area <= 0.5 * tau * best_perimeter) return u;
  return (best.x() * w + best.y() * u).normalized();
}

// The normal of a box face seen alone (the sample's mean normal n): the upright normal nearest
// to it (up or down for a face within 30 degrees of horizontal, horizontal for one within 30
// degrees of vertical), unless the points' spread along n is tighter than along the upright
// normal by more than half the inlier threshold. The three sampled normals, each estimated from
// a small neighbourhood of noisy points, tilt a narrow face (a strip of a box seen beside an
// occluder) by 10-20 degrees, which its points cannot tell from upright; a face that truly
// tilts, over its width, spreads its points along the upright normal by more than that band.
// Spreads are trimmed ranges (ctx.trim), on every ⌊n / 256⌋-th point.
namespace {
constexpr double kPi = 3.14159265358979323846;
Eigen::Vector3d uprightFaceNormal(const Eigen::Vector3d& n, const FitContext& ctx) {
  const double c = n.dot(ctx.up);
  Eigen::Vector3d u;
  if (std::abs(c) >= std::cos(kPi / 6.0)) {
    u = c > 0.0 ? ctx.up : Eigen::Vector3d(-ctx.up);
  } else if (std::abs(c) <= std::sin(kPi / 6.0)) {
    u = n - c * ctx.up;
    if (u.norm() < 1e-6) return n;
    u.normalize();
  } else {
    return n;
  }
  if ((u - n).norm() < 1e-12) return n;
  const std::vector<Eigen::Vector3d>& pts = *ctx.points;
  const std::size_t stride = std::max<std::size_t>(1, pts.size() / 256);
  const std::size_t m = (pts.size() + stride - 1) / stride;
  Scratch& scratch = threadScratch();
  reserveValues(scratch.along_n, m);
  reserveValues(scratch.along_u, m);
  for (std::size_t i = 0, j = 0; i < pts.size(); i += stride, ++j) {
    scratch.along_n[j] = pts[i].dot(n);
    scratch.along_u[j] = pts[i].dot(u);
  }
  double lo_n, hi_n, lo_u, hi_u;
  trimmedRange({scratch.along_n.data(), m}, ctx.trim, &lo_n, &hi_n);
  trimmedRange({scratch.along_u.data(), m}, ctx.trim, &lo_u, &hi_u);
  return (hi_u - lo_u) - (hi_n - lo_n) <= 0.5 * ctx.inlier_threshold ? u : n;
}
}  // namespace

std::optional<Box> fitBox(const MinimalSample& s, const FitContext& ctx) {
  const std::vector<Eigen::Vector3d>& pts = *ctx.points;
  if (pts.size() < 3) return std::nullopt;
  // Orientation.
  double best = 2.0;
  int bi = 0, bj = 1;
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j) {
      const double d = std::abs(s[i].n.dot(s[j].n));
      if (d < best) best = d, bi = i, bj = j;
    }
  Eigen::Vector3d a1, a2;
  if (best < 0.5) {  // two faces, normals more than 60 degrees apart
    a1 = s[bi].n;
    a2 = s[bj].n - s[bj].n.dot(a1) * a1;
  } else {  // one face: its mean normal; the second axis from up or the points
    Eigen::Vector3d m = s[0].n;
    for (int i = 1; i < 3; ++i) m += (s[i].n.dot(s[0].n) >= 0 ? 1.0 : -1.0) * s[i].n;
    a1 = uprightFaceNormal(m.normalized(), ctx);
    const Eigen::Vector3d ref = std::abs(a1.dot(ctx.up)) < 0.9 ? ctx.up : ctx.major_horizontal;
    a2 = ref - ref.dot(a1) * a1;
    if (a2.norm() < 0.1) {
      a2 = anyPerpendicular(a1);
    } else if (std::abs(a1.dot(ctx.up)) < 0.9) {
      a2 = faceInPlaneAxis(a1, a2.normalized(), pts, ctx.inlier_threshold);
    }
  }
  if (!a1.allFinite() || a2.norm() < 1e-6) return std::nullopt;
  a1.normalize();
  a2.normalize();
  Eigen::Matrix3d R;
  R.col(0) = a1;
  R.col(1) = a2;
  R.col(2) = a1.cross(a2).normalized();

  // Extents: trimmed ranges along the axes.
  const std::size_t n = pts.size();
  Scratch& scratch = threadScratch();
  std::vector<double>* proj = scratch.proj;
  std::vector<double>* face = scratch.face;
  for (int k = 0; k < 3; ++k) proj[k].resize(n);
  {
    const Coordinates xyz = coordinates(ctx, scratch);
    const double dirs[3][3] = {{R(0, 0), R(1, 0), R(2, 0)},
                               {R(0, 1), R(1, 1), R(2, 1)},
                               {R(0, 2), R(1, 2), R(2, 2)}};
    double* const out[3] = {proj[0].data(), proj[1].data(), proj[2].data()};
    projectPoints3(xyz.x, xyz.y, xyz.z, n, dirs, out);
  }
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) trimmedRange({proj[k].data(), n}, ctx.trim, &lo[k], &hi[k]);
  // Faces with points on them are placed at the median of their points. Only faces towards the
  // camera (at the origin, projection 0) can hold points: the low face of axis k when
  // lo[k] > 0, the high one when hi[k] < 0. A point belongs to the axis along which it lies
  // farthest out.
  int front[3];  // 0: low face, 1: high face, -1: none
  for (int k = 0; k < 3; ++k) front[k] = lo[k] > 0.0 ? 0 : (hi[k] < 0.0 ? 1 : -1);
  std::size_t count[3] = {0, 0, 0};  // points on each face, in face[k]
  if (front[0] >= 0 || front[1] >= 0 || front[2] >= 0) {
    double mid[3], half[3], plane[3];
    bool has_front[3];
    for (int k = 0; k < 3; ++k) {
      mid[k] = 0.5 * (lo[k] + hi[k]);
      half[k] = 0.5 * (hi[k] - lo[k]);
      plane[k] = front[k] == 0 ? lo[k] : hi[k];
      has_front[k] = front[k] >= 0;
    }
    for (int k = 0; k < 3; ++k) reserveValues(face[k], n + 4);
    double* const values[3] = {face[0].data(), face[1].data(), face[2].data()};
    boxFaceValues(proj[0].data(), proj[1].data(), proj[2].data(), n, mid, half, plane, has_front,
                  ctx.inlier_threshold, values, count);
  }
  const std::size_t min_face = facePointThreshold(n);
  for (int k = 0; k < 3; ++k) {
    double l = lo[k], h = hi[k];
    if (front[k] >= 0 && count[k] >= min_face)
      (front[k] == 0 ? l : h) = median({face[k].data(), count[k]});
    if (h - l < ctx.min_size) {
      const double mid = 0.5 * (l + h);
      l = mid - 0.5 * ctx.min_size;
      h = mid + 0.5 * ctx.min_size;
    }
    lo[k] = l;
    hi[k] = h;
  }
  Box box;
  const Eigen::Vector3d mid(0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]));
  box.center = R * mid;
  box.R_CB = Eigen::Quaterniond(R).normalized();
  box.size = Eigen::Vector3d(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  if (!box.center.allFinite() || !box.size.allFinite()) return std::nullopt;
  return box;
}

std::vector<Cylinder> fitCylinders(const MinimalSample& s, const FitContext& ctx) {
  std::vector<Cylinder> out;
  if (ctx.points->size() < 6) return out;
  struct AxisCandidate {
    Eigen::Vector3d axis;
    double cost;  // inconsistency of the sample's normals with the axis
  };
  // At most 1 + 3 + 3 candidates (no allocation: fitted for every sample).
  AxisCandidate candidates[7];
  std::size_t n_candidates = 0;
  auto add = [&](const Eigen::Vector3d& axis, double cost) {
    candidates[n_candidates++] = AxisCandidate{axis, cost};
  };
  // How well a normal fits the axis: on the side (⊥) or on a cap (∥).
  auto misfit = [](const Eigen::Vector3d& n, const Eigen::Vector3d& a) {
    const double d = std::abs(n.dot(a));
    return std::min(d * d, (1.0 - d) * (1.0 - d));
  };
  // (A) all three on the side: the axis is the direction most perpendicular to all normals.
  {
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    for (const OrientedPoint& o : s) M += o.n * o.n.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);
    if (eig.eigenvalues()(1) > 0.1)
      add(eig.eigenvectors().col(0).normalized(), eig.eigenvalues()(0));
  }
  // (B) point c on a cap (its normal is the axis); the others on the side or a cap, at least
  // one on the side.
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector3d& a = s[c].n;
    double cost = 0.0;
    bool side = false;
    for (int j = 0; j < 3; ++j) {
      if (j == c) continue;
      cost += misfit(s[j].n, a);
      side = side || std::abs(s[j].n.dot(a)) < 0.34;  // within 20 degrees of perpendicular
    }
    if (side) add(a, cost);
  }
  // (C) two side points (PCL's two-point cylinder), the third on the side or a cap.
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d axis = s[i].n.cross(s[(i + 1) % 3].n);
    if (axis.norm() < 0.25) continue;  // normals within 15 degrees: no axis
    const Eigen::Vector3d a = axis.normalized();
    add(a, 0.02 + misfit(s[(i + 2) % 3].n, a));
  }
  std::sort(candidates, candidates + n_candidates,
            [](const AxisCandidate& a, const AxisCandidate& b) { return a.cost < b.cost; });
  Eigen::Vector3d axes[kMaxCylinderCandidates];  // distinct axes tried so far
  std::size_t n_axes = 0;
  for (std::size_t ci = 0; ci < n_candidates; ++ci) {
    const AxisCandidate& cand = candidates[ci];
    if (n_axes >= kMaxCylinderCandidates || cand.cost > 0.12) break;
    bool duplicate = false;
    for (std::size_t ai = 0; ai < n_axes; ++ai)
      duplicate = duplicate || std::abs(axes[ai].dot(cand.axis)) > 0.9986;
    if (duplicate) continue;  // within 3 degrees of a better candidate
    axes[n_axes++] = cand.axis;
    std::optional<Cylinder> c = completeCylinder(cand.axis, ctx, s);
    if (!c) continue;
    // Every sample point must be explained: on the side (at the radius) or on a cap (within
    // the radius).
    bool explained = true;
    const double tol = 0.25 * c->radius + ctx.inlier_threshold;
    for (const OrientedPoint& o : s) {
      const Eigen::Vector3d w = o.p - c->center;
      const double t = w.dot(c->axis);
      const double rho = (w - t * c->axis).norm();
      const bool on_side = std::abs(rho - c->radius) < tol;
      const bool on_cap = rho < c->radius + tol && std::abs(std::abs(t) - 0.5 * c->height) < tol;
      explained = explained && (on_side || on_cap);
    }
    if (explained) out.push_back(*c);
  }
  return out;
}

std::optional<Sphere> fitSphere(const MinimalSample& s, const FitContext& ctx) {
  // Least squares of c + r n_i = p_i: 3c + r S = P, S·c + 3r = Σ n_i·p_i.
  Eigen::Vector3d S = Eigen::Vector3d::Zero(), P = Eigen::Vector3d::Zero();
  double np = 0.0;
  for (const OrientedPoint& o : s) {
    S += o.n;
    P += o.p;
    np += o.n.dot(o.p);
  }
  const double schur = 3.0 - S.squaredNorm() / 3.0;  // = 3 (1 - |mean normal|²)
  if (schur < 0.06) return std::nullopt;             // normals nearly parallel
  const double r = (np - S.dot(P) / 3.0) / schur;
  if (!(r >= ctx.min_radius && r <= ctx.max_radius)) return std::nullopt;
  const Eigen::Vector3d c = (P - r * S) / 3.0;
  double ss = 0.0;
  for (const OrientedPoint& o : s) ss += (c + r * o.n - o.p).squaredNorm();
  if (std::sqrt(ss / 3.0) > 0.2 * r + 0.003) return std::nullopt;
  Sphere sphere;
  sphere.center = c;
  sphere.radius = r;
  if (ctx.points && !refineSphere(*ctx.points, ctx, &sphere.center, &sphere.radius))
    return std::nullopt;
  if (!sphere.center.allFinite()) return std::nullopt;
  return sphere;
}

}  // namespace cairn::perception::detail
