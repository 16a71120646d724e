#include "cairn/synthetic/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>

#include "cairn/core/error.h"
#include "cairn/core/validation.h"
#include "cairn/synthetic/ray_cast.h"

namespace cairn::synthetic {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool finiteNonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

/// Pixel rectangle [u0, u1] x [v0, v1] outside which an object cannot appear.
struct PixelRect {
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;
  bool contains(int u, int v) const { return u >= u0 && u <= u1 && v >= v0 && v <= v1; }
};

/// The bounding rectangle of the projected corners of the object's bounds in frame C. When all
/// corners are in front of the camera, perspective projection keeps the convex hull of the
/// corners convex, so the rectangle bounds the object's image; otherwise the whole image.
PixelRect imageBounds(const Primitive& primitive_C, const CameraIntrinsics& intrinsics) {
  PixelRect all{0, intrinsics.width - 1, 0, intrinsics.height - 1};
  const Eigen::AlignedBox3d box = primitive_C.bounds();
  double u_min = std::numeric_limits<double>::infinity(), u_max = -u_min;
  double v_min = u_min, v_max = -u_min;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner));
    if (!(p.z() > 1e-6)) return all;
    const Eigen::Vector2d uv = intrinsics.project(p);
    u_min = std::min(u_min, uv.x());
    u_max = std::max(u_max, uv.x());
    v_min = std::min(v_min, uv.y());
    v_max = std::max(v_max, uv.y());
  }
  auto clampInt = [](double value, int lo, int hi) {
    if (!(value > lo)) return lo;
    if (!(value < hi)) return hi;
    return static_cast<int>(value);
  };
  PixelRect rect;
  rect.u0 = clampInt(std::floor(u_min) - 1.0, 0, intrinsics.width);
  rect.u1 = clampInt(std::ceil(u_max) + 1.0, -1, intrinsics.width - 1);
  rect.v0 = clampInt(std::floor(v_min) - 1.0, 0, intrinsics.height);
  rect.v1 = clampInt(std::ceil(v_max) + 1.0, -1, intrinsics.height - 1);
  return rect;
}

}  // namespace

bool RenderOptions::isValid(std::string* why) const {
  if (!finiteNonNegative(noise_a) || !finiteNonNegative(noise_b) || !std::isfinite(noise_z0)) {
    return fail(why, "render noise coefficients must be finite and non-negative");
  }
  if (!std::isfinite(quantization_k) || quantization_k <= 0.0) {
    return fail(why, "render quantization_k must be positive and finite");
  }
  if (!finiteNonNegative(min_depth) || !std::isfinite(max_depth) || !(min_depth < max_depth)) {
    return fail(why, "render depth range needs 0 <= min_depth < max_depth, finite");
  }
  if (!std::isfinite(max_incidence_deg) || max_incidence_deg <= 0.0 || max_incidence_deg > 90.0) {
    return fail(why, "render max_incidence_deg must be in (0, 90]");
  }
  return true;
}

double axialNoiseSigma(double z, double theta, const RenderOptions& options) {
  if (!options.noise) return 0.0;
  const double dz = z - options.noise_z0;
  double sigma = options.noise_a + options.noise_b * dz * dz;
  if (options.incidence_noise && z > 0.0) {
    const double rest = std::max(kPi / 2.0 - theta, 1e-6);
    sigma += 0.0001 / std::sqrt(z) * theta * theta / (rest * rest);
  }
  return sigma;
}

double quantizeDepth(double z, double k) {
  const double steps = std::round(1.0 / (k * z));
  if (steps < 1.0) return 1.0 / k;  // the farthest representable depth
  return 1.0 / (k * steps);
}

std::uint32_t mosdLabel(int id) {
  if (id == kTableId) return 1u;
  return static_cast<std::uint32_t>(10 * id);
}

std::uint32_t objectColor(int id) {
  if (id == kTableId) return 0x9a9a9au;
  static constexpr std::array<std::uint32_t, 12> kPalette = {
      0xe6194bu, 0x3cb44bu, 0xffe119u, 0x4363d8u, 0xf58231u, 0x911eb4u,
      0x46f0f0u, 0xf032e6u, 0xbcf60cu, 0xfabebeu, 0x008080u, 0x9a6324u};
  const int index = ((id - 2) % 12 + 12) % 12;
  return kPalette[static_cast<std::size_t>(index)];
}

PointCloud renderScene(const Scene& scene_W, const Eigen::Isometry3d& X_WC,
                       const CameraIntrinsics& intrinsics, const RenderOptions& options, Rng& rng) {
  std::string why;
  if (!intrinsics.isValid(&why)) throw InputError("renderScene: " + why);
  if (!options.isValid(&why)) throw InputError("renderScene: " + why);
  throwInputErrorUnless(X_WC.matrix().allFinite(), "renderScene: camera pose X_WC is not finite");
  const std::string table_problem = scene_W.table.problem();
  throwInputErrorUnless(table_problem.empty(), "renderScene: table: " + table_problem);
  std::set<int> ids;
  for (const SceneObject& object : scene_W.objects) {
    throwInputErrorUnless(object.id >= 2, "renderScene: object id " + std::to_string(object.id) +
                                              " is below 2 (mOSD ids start at 2)");
    throwInputErrorUnless(object.id <= 400000000,
                          "renderScene: object id " + std::to_string(object.id) + " is too large");
    throwInputErrorUnless(ids.insert(object.id).second,
                          "renderScene: object id " + std::to_string(object.id) + " is repeated");
    const std::string problem = object.primitive.problem();
    throwInputErrorUnless(problem.empty(),
                          "renderScene: object " + std::to_string(object.id) + ": " + problem);
  }

  const Scene scene_C = toCameraFrame(scene_W, X_WC);
  std::vector<PixelRect> rects;
  rects.reserve(scene_C.objects.size());
  for (const SceneObject& object : scene_C.objects) {
    rects.push_back(imageBounds(object.primitive, intrinsics));
  }

  PointCloud cloud;
  cloud.width = static_cast<std::uint32_t>(intrinsics.width);
  cloud.height = static_cast<std::uint32_t>(intrinsics.height);
  const std::size_t n = static_cast<std::size_t>(intrinsics.width) * intrinsics.height;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.points.assign(n, Eigen::Vector3f(nan, nan, nan));
  cloud.colors.assign(n, 0u);
  cloud.labels.assign(n, 0u);

  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  const double cos_max_incidence = std::cos(options.max_incidence_deg * kPi / 180.0);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  for (int v = 0; v < intrinsics.height; ++v) {
    for (int u = 0; u < intrinsics.width; ++u) {
      const Eigen::Vector3d d = intrinsics.rayDirection(u, v);  // d.z() == 1: t is the depth
      std::optional<RayHit> best = intersectRay(scene_C.table, origin, d);
      for (std::size_t i = 0; i < scene_C.objects.size(); ++i) {
        if (!rects[i].contains(u, v)) continue;
        std::optional<RayHit> hit = intersectRay(scene_C.objects[i].primitive, origin, d);
        if (hit && (!best || hit->t < best->t)) {
          hit->id = scene_C.objects[i].id;
          best = hit;
        }
      }
      if (!best) continue;
      const double z = best->t;
      const double cos_incidence = std::abs(best->normal.dot(d)) / d.norm();
      if (cos_incidence < cos_max_incidence) continue;
      double z_measured = z;
      if (options.noise) {
        const double theta = std::acos(std::min(1.0, cos_incidence));
        z_measured += axialNoiseSigma(z, theta, options) * gaussian(rng);
      }
      if (options.quantize && z_measured > 0.0) {
        z_measured = quantizeDepth(z_measured, options.quantization_k);
      }
      if (!(z_measured >= options.min_depth && z_measured <= options.max_depth)) continue;
      const std::size_t index = static_cast<std::size_t>(v) * intrinsics.width + u;
      cloud.points[index] = (z_measured * d).cast<float>();
      cloud.labels[index] = mosdLabel(best->id);
      cloud.colors[index] = objectColor(best->id);
    }
  }
  return cloud;
}

PointCloud renderScene(const Scene& scene_W, const Eigen::Isometry3d& X_WC,
                       const CameraIntrinsics& intrinsics, const RenderOptions& options) {
  Rng rng(options.seed);
  return renderScene(scene_W, X_WC, intrinsics, options, rng);
}

}  // namespace cairn::synthetic
