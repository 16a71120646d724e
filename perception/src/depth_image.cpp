#include "cairn/perception/depth_image.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "cairn/core/error.h"

namespace cairn::perception {
namespace {

constexpr float kNoData = std::numeric_limits<float>::quiet_NaN();

// Least squares of a = f * b + c over pairs; returns false when ill-conditioned.
struct LineFit {
  double sbb = 0, sb = 0, sa = 0, sab = 0, saa = 0;
  int n = 0;
  void add(double a, double b) {
    sbb += b * b;
    sb += b;
    sa += a;
    sab += a * b;
    saa += a * a;
    ++n;
  }
  bool solve(double* f, double* c, double* rms) const {
    const double det = n * sbb - sb * sb;
    if (n < 10 || !(std::abs(det) > 1e-12 * std::max(1.0, n * sbb))) return false;
    *f = (n * sab - sb * sa) / det;
    *c = (sa - *f * sb) / n;
    // Residual sum of squares: Σ(a - f b - c)².
    const double rss = saa + (*f) * (*f) * sbb + n * (*c) * (*c) - 2 * (*f) * sab - 2 * (*c) * sa +
                       2 * (*f) * (*c) * sb;
    *rms = std::sqrt(std::max(rss, 0.0) / n);
    return std::isfinite(*f) && std::isfinite(*c);
  }
};

}  // namespace

bool PinholeIntrinsics::isValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(std::isfinite(fx) && fx > 0 && std::isfinite(fy) && fy > 0))
    return fail("focal lengths must be positive and finite");
  if (!(std::isfinite(cx) && std::isfinite(cy))) return fail("principal point must be finite");
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    return fail("image size must be between 1 and 16384 pixels per side");
  return true;
}

double kinectAxialNoise(double z) {
  using N = KinectAxialNoise;
  return N::kBase + N::kQuadratic * (z - N::kNearest) * (z - N::kNearest);
}

double kinectAxialNoise(double z, double theta) {
  constexpr double kHalfPi = 1.57079632679489661923;
  const double t = std::clamp(theta, 0.0, 85.0 / 90.0 * kHalfPi);
  const double rest = kHalfPi - t;
  return kinectAxialNoise(z) + (z > 0.0 ? 0.0001 / std::sqrt(z) * t * t / (rest * rest) : 0.0);
}

DepthImage::DepthImage(const PinholeIntrinsics& intrinsics, std::vector<float> depth)
    : intrinsics_(intrinsics), depth_(std::move(depth)) {
  std::string why;
  if (!intrinsics_.isValid(&why)) throw InputError("depth image intrinsics: " + why);
  const std::size_t n =
      static_cast<std::size_t>(intrinsics_.width) * static_cast<std::size_t>(intrinsics_.height);
  if (depth_.size() != n) {
    std::ostringstream m;
    m << "depth image has " << depth_.size() << " values, expected " << intrinsics_.width << " x "
      << intrinsics_.height;
    throw InputError(m.str());
  }
  for (float& d : depth_)
    if (!(std::isfinite(d) && d > 0.0f)) d = kNoData;
}

DepthImage DepthImage::fromCloud(const PointCloud& cloud, const PinholeIntrinsics& unorganized) {
  if (!cloud.isOrganized()) return fromPoints(cloud.points, unorganized);
  const std::size_t n = static_cast<std::size_t>(cloud.width) * cloud.height;
  throwInputErrorUnless(cloud.points.size() == n && cloud.width > 0,
                        "organized cloud: point count does not match width x height");
  PinholeIntrinsics k;
  k.width = static_cast<int>(cloud.width);
  k.height = static_cast<int>(cloud.height);
  k.cx = 0.5 * (k.width - 1);
  k.cy = 0.5 * (k.height - 1);
  k.fx = k.fy = 525.0 * k.width / 640.0;
  // Fit the intrinsics to the points (every 3rd pixel in both directions is plenty).
  LineFit fu, fv;
  for (std::uint32_t v = 0; v < cloud.height; v += 3) {
    for (std::uint32_t u = 0; u < cloud.width; u += 3) {
      const Eigen::Vector3f& p = cloud.points[static_cast<std::size_t>(v) * cloud.width + u];
      if (!p.allFinite() || !(p.z() > 0.0f)) continue;
      fu.add(u, p.x() / p.z());
      fv.add(v, p.y() / p.z());
    }
  }
  double fx, cx, rx, fy, cy, ry;
  if (fu.solve(&fx, &cx, &rx) && fv.solve(&fy, &cy, &ry) && fx > 0 && fy > 0 && rx < 0.75 &&
      ry < 0.75) {
    k.fx = fx;
    k.cx = cx;
    k.fy = fy;
    k.cy = cy;
  }
  std::vector<float> depth(n, kNoData);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (p.allFinite() && p.z() > 0.0f) depth[i] = p.z();
  }
  return DepthImage(k, std::move(depth));
}

DepthImage DepthImage::fromPoints(const std::vector<Eigen::Vector3f>& points_C,
                                  const PinholeIntrinsics& intrinsics) {
  std::string why;
  if (!intrinsics.isValid(&why)) throw InputError("depth image intrinsics: " + why);
  DepthImage image(intrinsics, std::vector<float>(static_cast<std::size_t>(intrinsics.width) *
                                                      static_cast<std::size_t>(intrinsics.height),
                                                  kNoData));
  for (const Eigen::Vector3f& p : points_C) {
    if (!p.allFinite() || !(p.z() > 0.0f)) continue;
    int u, v;
    if (!image.project(p.cast<double>(), &u, &v)) continue;
    float& d = image.depth_[static_cast<std::size_t>(v) * intrinsics.width + u];
    if (!(d <= p.z())) d = p.z();  // NaN or farther: keep the nearest
  }
  return image;
}

void DepthImage::fillWithTable(const Table& table) {
  const PinholeIntrinsics& k = intrinsics_;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      float& d = depth_[static_cast<std::size_t>(v) * k.width + u];
      if (std::isfinite(d)) continue;
      const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const double denom = table.normal.dot(ray);
      if (std::abs(denom) < 1e-9) continue;
      const double z = -table.offset / denom;  // point z * ray lies on the plane
      if (!(z > 0.0) || !std::isfinite(z)) continue;
      if (!table.containsProjection(z * ray)) continue;
      d = static_cast<float>(z);
    }
  }
}

double DepthImage::depth(int u, int v) const {
  if (u < 0 || v < 0 || u >= intrinsics_.width || v >= intrinsics_.height || depth_.empty())
    return std::numeric_limits<double>::quiet_NaN();
  return depth_[static_cast<std::size_t>(v) * intrinsics_.width + u];
}

bool DepthImage::project(const Eigen::Vector3d& p_C, int* u, int* v) const {
  if (!(p_C.z() > 1e-6)) return false;
  const double fu = intrinsics_.fx * p_C.x() / p_C.z() + intrinsics_.cx;
  const double fv = intrinsics_.fy * p_C.y() / p_C.z() + intrinsics_.cy;
  if (!(fu > -0.5 && fv > -0.5 && fu < intrinsics_.width - 0.5 && fv < intrinsics_.height - 0.5))
    return false;
  *u = static_cast<int>(std::lround(fu));
  *v = static_cast<int>(std::lround(fv));
  *u = std::clamp(*u, 0, intrinsics_.width - 1);
  *v = std::clamp(*v, 0, intrinsics_.height - 1);
  return true;
}

double DepthImage::observedDepth(const Eigen::Vector3d& p_C) const {
  int u, v;
  if (depth_.empty() || !project(p_C, &u, &v)) return std::numeric_limits<double>::quiet_NaN();
  return depth_[static_cast<std::size_t>(v) * intrinsics_.width + u];
}

int DepthImage::validPixels() const {
  return static_cast<int>(
      std::count_if(depth_.begin(), depth_.end(), [](float d) { return std::isfinite(d); }));
}

}  // namespace cairn::perception
