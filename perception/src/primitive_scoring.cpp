#include "primitive_scoring.h"
#include "target_clones.h"

#include <algorithm>
#include <cmath>

namespace cairn::perception::detail {

// Distances are computed in single precision on coordinates relative to the points' centroid
// (nothing is lost at table-top scales) in plain loops that GCC vectorizes (SSE2, and AVX2 where
// the CPU has it); sums are accumulated in float lanes and flushed to double every 1024 points.

ScoringPoints::ScoringPoints(const std::vector<Eigen::Vector3d>& points) {
  origin_ = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) origin_ += p;
  if (!points.empty()) origin_ /= static_cast<double>(points.size());
  x_.reserve(points.size());
  y_.reserve(points.size());
  z_.reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    x_.push_back(static_cast<float>(p.x() - origin_.x()));
    y_.push_back(static_cast<float>(p.y() - origin_.y()));
    z_.push_back(static_cast<float>(p.z() - origin_.z()));
  }
}

namespace {

// The kernels: plain loops over the coordinate arrays, written so that GCC vectorizes them (no
// Eigen types inside: they are also compiled for AVX2 by target_clones, and Eigen's layout must
// not depend on the target; the file is compiled with -fno-math-errno -fno-trapping-math, see
// perception/CMakeLists.txt). Lanes of kLanes partial sums in float, flushed to double every
// kBlock points; the point's squared distance is min'ed with τ² (truncated SSE) and counted as
// an inlier below τ².
constexpr std::size_t kLanes = 16;
constexpr std::size_t kBlock = 1024;  // a multiple of kLanes

// Runs the statements given (they set `float d2`, the squared distance of point p) over [0, n).
#define CAIRN_SCORE_LOOP(...)                                \
  double total = 0.0;                                        \
  int count = 0;                                             \
  std::size_t i = 0;                                         \
  while (i < n) {                                            \
    const std::size_t end = n - i < kBlock ? n : i + kBlock; \
    float acc[kLanes] = {};                                  \
    int cnt[kLanes] = {};                                    \
    for (; i + kLanes <= end; i += kLanes) {                 \
      for (std::size_t j = 0; j < kLanes; ++j) {             \
        const std::size_t p = i + j;                         \
        float d2;                                            \
        __VA_ARGS__                                          \
        cnt[j] += d2 < tau2 ? 1 : 0;                         \
        acc[j] += d2 < tau2 ? d2 : tau2;                     \
      }                                                      \
    }                                                        \
    for (; i < end; ++i) {                                   \
      const std::size_t p = i;                               \
      float d2;                                              \
      __VA_ARGS__                                            \
      cnt[0] += d2 < tau2 ? 1 : 0;                           \
      acc[0] += d2 < tau2 ? d2 : tau2;                       \
    }                                                        \
    for (std::size_t j = 0; j < kLanes; ++j) {               \
      total += static_cast<double>(acc[j]);                  \
      count += cnt[j];                                       \
    }                                                        \
  }                                                          \
  out->sse = total;                                          \
  out->inliers = count;

struct Sums {
  double sse;
  int inliers;
};

// Small helpers (macros: usable unchanged in every target clone).
#define CAIRN_SQ(v) ((v) * (v))
#define CAIRN_POS(v) ((v) > 0.0f ? (v) : 0.0f)
#define CAIRN_NEG(v) ((v) < 0.0f ? (v) : 0.0f)
#define CAIRN_MAX(a, b) ((a) > (b) ? (a) : (b))

// Box: rotation R (row-major, columns are the box axes in C), centre c, half sizes h.
// Outside: distance to the nearest point of the box; inside: to the nearest face.
CAIRN_CLONES_AVX2 void boxKernel(const float* x, const float* y, const float* z, std::size_t n,
                                 const float* R, const float* c, const float* h, float tau2,
                                 Sums* out) {
  const float r00 = R[0], r01 = R[1], r02 = R[2], r10 = R[3], r11 = R[4], r12 = R[5], r20 = R[6],
              r21 = R[7], r22 = R[8];
  const float cx = c[0], cy = c[1], cz = c[2], hx = h[0], hy = h[1], hz = h[2];
  CAIRN_SCORE_LOOP({
    const float wx = x[p] - cx, wy = y[p] - cy, wz = z[p] - cz;
    const float dx = __builtin_fabsf(r00 * wx + r10 * wy + r20 * wz) - hx;
    const float dy = __builtin_fabsf(r01 * wx + r11 * wy + r21 * wz) - hy;
    const float dz = __builtin_fabsf(r02 * wx + r12 * wy + r22 * wz) - hz;
    const float mxy = CAIRN_MAX(dx, dy);
    const float m = CAIRN_MAX(mxy, dz);
    const float in = CAIRN_NEG(m);
    const float px = CAIRN_POS(dx), py = CAIRN_POS(dy), pz = CAIRN_POS(dz);
    d2 = px * px + py * py + pz * pz + in * in;
  })
}

// Cylinder: unit axis a, centre c, radius r, half height h.
CAIRN_CLONES_AVX2 void cylinderKernel(const float* x, const float* y, const float* z, std::size_t n,
                                      const float* a, const float* c, float r, float h, float tau2,
                                      Sums* out) {
  const float ax = a[0], ay = a[1], az = a[2], cx = c[0], cy = c[1], cz = c[2];
  CAIRN_SCORE_LOOP({
    const float wx = x[p] - cx, wy = y[p] - cy, wz = z[p] - cz;
    const float t = ax * wx + ay * wy + az * wz;
    const float rho2 = wx * wx + wy * wy + wz * wz - t * t;
    const float dr = __builtin_sqrtf(CAIRN_POS(rho2)) - r;
    const float da = __builtin_fabsf(t) - h;
    const float m = CAIRN_MAX(dr, da);
    const float in = CAIRN_NEG(m);
    const float pr = CAIRN_POS(dr), pa = CAIRN_POS(da);
    d2 = pr * pr + pa * pa + in * in;
  })
}

// Sphere: centre c, radius r.
CAIRN_CLONES_AVX2 void sphereKernel(const float* x, const float* y, const float* z, std::size_t n,
                                    const float* c, float r, float tau2, Sums* out) {
  const float cx = c[0], cy = c[1], cz = c[2];
  CAIRN_SCORE_LOOP({
    const float dx = x[p] - cx, dy = y[p] - cy, dz = z[p] - cz;
    const float d = __builtin_sqrtf(dx * dx + dy * dy + dz * dz) - r;
    d2 = d * d;
  })
}

#undef CAIRN_SCORE_LOOP
#undef CAIRN_SQ
#undef CAIRN_POS
#undef CAIRN_NEG
#undef CAIRN_MAX

Score toScore(const Sums& s) {
  Score out;
  out.inliers = s.inliers;
  out.sse = s.sse;
  return out;
}

Score scoreBox(const Box& b, const ScoringPoints& pts, double tau) {
  const Eigen::Matrix3d R = b.R_CB.toRotationMatrix();
  const Eigen::Vector3d c = b.center - pts.origin();
  float Rf[9], cf[3], hf[3];
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) Rf[3 * r + k] = static_cast<float>(R(r, k));
  for (int k = 0; k < 3; ++k) {
    cf[k] = static_cast<float>(c[k]);
    hf[k] = static_cast<float>(0.5 * b.size[k]);
  }
  Sums s{};
  boxKernel(pts.x(), pts.y(), pts.z(), pts.size(), Rf, cf, hf, static_cast<float>(tau * tau), &s);
  return toScore(s);
}

Score scoreCylinder(const Cylinder& cyl, const ScoringPoints& pts, double tau) {
  const Eigen::Vector3d c = cyl.center - pts.origin();
  const float af[3] = {static_cast<float>(cyl.axis.x()), static_cast<float>(cyl.axis.y()),
                       static_cast<float>(cyl.axis.z())};
  const float cf[3] = {static_cast<float>(c.x()), static_cast<float>(c.y()),
                       static_cast<float>(c.z())};
  Sums s{};
  cylinderKernel(pts.x(), pts.y(), pts.z(), pts.size(), af, cf, static_cast<float>(cyl.radius),
                 0.5f * static_cast<float>(cyl.height), static_cast<float>(tau * tau), &s);
  return toScore(s);
}

Score scoreSphere(const Sphere& sp, const ScoringPoints& pts, double tau) {
  const Eigen::Vector3d c = sp.center - pts.origin();
  const float cf[3] = {static_cast<float>(c.x()), static_cast<float>(c.y()),
                       static_cast<float>(c.z())};
  Sums s{};
  sphereKernel(pts.x(), pts.y(), pts.z(), pts.size(), cf, static_cast<float>(sp.radius),
               static_cast<float>(tau * tau), &s);
  return toScore(s);
}

}  // namespace

Score scorePrimitive(const Primitive& primitive, const ScoringPoints& points, double tau) {
  if (const Box* b = primitive.box()) return scoreBox(*b, points, tau);
  if (const Cylinder* c = primitive.cylinder()) return scoreCylinder(*c, points, tau);
  return scoreSphere(*primitive.sphere(), points, tau);
}

}  // namespace cairn::perception::detail
