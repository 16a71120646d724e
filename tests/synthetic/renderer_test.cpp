// The Kinect-like renderer: depth against the geometry and the noise model, labels against an
// independent sphere-tracing of the signed distance fields, occlusion, determinism.
#include "cairn/synthetic/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <optional>

#include "cairn/core/error.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/ray_cast.h"
#include "cairn/synthetic/scene_builder.h"

namespace cairn::synthetic {
namespace {

RenderOptions exactOptions() {
  RenderOptions options;
  options.noise = false;
  options.quantize = false;
  return options;
}

struct Stats {
  double mean = 0.0;
  double std = 0.0;
  std::size_t count = 0;
};

Stats statsOf(const std::vector<double>& values) {
  Stats s;
  s.count = values.size();
  if (values.empty()) return s;
  for (double v : values) s.mean += v;
  s.mean /= static_cast<double>(values.size());
  for (double v : values) s.std += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(s.std / static_cast<double>(values.size()));
  return s;
}

/// Depth errors of table pixels for a camera straight above the table at height h.
std::vector<double> planeDepthErrors(double h, const RenderOptions& options, std::uint64_t seed) {
  SceneBuilder builder(4.0, 4.0);
  const Eigen::Isometry3d X_WC = lookAt(Eigen::Vector3d(0, 0, h), Eigen::Vector3d::Zero());
  Rng rng(seed);
  const PointCloud cloud = renderScene(builder.scene(), X_WC, CameraIntrinsics{}, options, rng);
  std::vector<double> errors;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (cloud.labels[i] != 1u) continue;
    errors.push_back(static_cast<double>(cloud.points[i].z()) - h);
  }
  return errors;
}

TEST(RendererTest, NoiseFreePlaneHasExactDepthEverywhere) {
  const std::vector<double> errors = planeDepthErrors(1.0, exactOptions(), 1);
  ASSERT_EQ(errors.size(), 640u * 480u);  // the 4 m table fills the view
  for (double e : errors) ASSERT_NEAR(e, 0.0, 1e-6);
}

TEST(RendererTest, PlaneNoiseMatchesNguyenModel) {
  RenderOptions options;
  options.quantize = false;
  options.incidence_noise = false;
  for (double h : {0.8, 1.0, 1.8}) {
    const Stats s = statsOf(planeDepthErrors(h, options, 7));
    const double sigma = 0.0012 + 0.0019 * (h - 0.4) * (h - 0.4);
    EXPECT_NEAR(axialNoiseSigma(h, 0.0, options), sigma, 1e-15);
    ASSERT_GT(s.count, 300000u);
    EXPECT_LT(std::abs(s.mean), 5.0 * sigma / std::sqrt(static_cast<double>(s.count))) << h;
    EXPECT_NEAR(s.std / sigma, 1.0, 0.02) << "depth " << h;
  }
}

TEST(RendererTest, QuantizationStepsInverseDepth) {
  const double k = 2.85e-3;
  for (double z : {0.5, 0.75, 1.0, 1.3, 2.0, 3.5}) {
    const double zq = quantizeDepth(z, k);
    const double steps = 1.0 / (k * zq);
    EXPECT_NEAR(steps, std::round(steps), 1e-6);
    EXPECT_LE(std::abs(zq - z), 0.5 * k * z * z * 1.01) << z;  // step q(z) ~= k z^2
  }
  // An oblique view of the table: every measured depth is the quantized true depth.
  SceneBuilder builder(6.0, 6.0);
  const Eigen::Isometry3d X_WC = lookAt(Eigen::Vector3d(-0.9, 0, 0.8), Eigen::Vector3d(0.2, 0, 0));
  RenderOptions options = exactOptions();
  options.quantize = true;
  Rng rng(3);
  const PointCloud cloud = renderScene(builder.scene(), X_WC, CameraIntrinsics{}, options, rng);
  const Scene scene_C = toCameraFrame(builder.scene(), X_WC);
  const CameraIntrinsics intrinsics;
  int checked = 0;
  for (int v = 0; v < 480; v += 5) {
    for (int u = 0; u < 640; u += 5) {
      const std::size_t i = static_cast<std::size_t>(v) * 640 + u;
      if (cloud.labels[i] != 1u) continue;
      const std::optional<RayHit> hit =
          castRay(scene_C, Eigen::Vector3d::Zero(), intrinsics.rayDirection(u, v));
      ASSERT_TRUE(hit);
      EXPECT_NEAR(cloud.points[i].z(), quantizeDepth(hit->t, k), 2e-6 * hit->t);
      ++checked;
    }
  }
  EXPECT_GT(checked, 5000);
}

TEST(RendererTest, NoisyQuantizedPlaneStdCombinesBoth) {
  RenderOptions options;
  options.incidence_noise = false;
  const Stats s = statsOf(planeDepthErrors(1.0, options, 11));
  const double sigma = 0.0012 + 0.0019 * 0.36;
  const double q = 2.85e-3;
  const double expected = std::sqrt(sigma * sigma + q * q / 12.0);
  EXPECT_NEAR(s.std / expected, 1.0, 0.05);
  EXPECT_LT(std::abs(s.mean), 2e-4);
}

TEST(RendererTest, SphereDepthWithinNoiseModel) {
  SceneBuilder builder(4.0, 4.0);
  const double r = 0.1;
  const int id = builder.addSphereOnTable(r, 0.0, 0.0);
  const Eigen::Isometry3d X_WC = lookAt(Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d::Zero());
  const Scene scene_C = toCameraFrame(builder.scene(), X_WC);
  const Eigen::Vector3d c_C = scene_C.objects[0].primitive.center();
  const CameraIntrinsics intrinsics;

  // Noise free: every sphere pixel lies on the sphere, and the pixel count is the area of the
  // projected disc (the silhouette cone's half angle is asin(r / D)).
  Rng rng0(0);
  const PointCloud exact = renderScene(builder.scene(), X_WC, intrinsics, exactOptions(), rng0);
  std::size_t sphere_pixels = 0;
  for (std::size_t i = 0; i < exact.points.size(); ++i) {
    if (exact.labels[i] != 10u * id) continue;
    ++sphere_pixels;
    EXPECT_NEAR((exact.points[i].cast<double>() - c_C).norm(), r, 1e-5);
  }
  const double D = 1.0 - r;
  const double disc_radius_px = 525.0 * std::tan(std::asin(r / D));
  EXPECT_NEAR(sphere_pixels / (M_PI * disc_radius_px * disc_radius_px), 1.0, 0.02);

  // Noisy: the depth error against the exact ray hit has zero mean and std sigma(z).
  RenderOptions options;
  options.quantize = false;
  options.incidence_noise = false;
  Rng rng(5);
  const PointCloud noisy = renderScene(builder.scene(), X_WC, intrinsics, options, rng);
  std::vector<double> normalized;
  std::vector<double> radial;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * 640 + u;
      if (noisy.labels[i] != 10u * id) continue;
      const std::optional<RayHit> hit =
          castRay(scene_C, Eigen::Vector3d::Zero(), intrinsics.rayDirection(u, v));
      ASSERT_TRUE(hit);
      ASSERT_EQ(hit->id, id);
      const double z = noisy.points[i].z();
      normalized.push_back((z - hit->t) / axialNoiseSigma(hit->t, 0.0, options));
      radial.push_back((noisy.points[i].cast<double>() - c_C).norm() - r);
    }
  }
  ASSERT_GT(normalized.size(), 10000u);
  const Stats s = statsOf(normalized);
  EXPECT_LT(std::abs(s.mean), 5.0 / std::sqrt(static_cast<double>(s.count)));
  EXPECT_NEAR(s.std, 1.0, 0.04);
  // Radial error: the noise is along the ray, so it is at most sigma * |d| in size, less where
  // the surface is oblique.
  const Stats sr = statsOf(radial);
  const double sigma_top = axialNoiseSigma(0.8, 0.0, options);
  EXPECT_LT(std::abs(sr.mean), 0.2 * sigma_top);
  EXPECT_LT(sr.std, 1.1 * sigma_top);
  EXPECT_GT(sr.std, 0.3 * sigma_top);
}

/// Distance from p_W to the table rectangle |x| <= a, |y| <= b, z = 0 (a thin plate).
double tableDistance(const Eigen::Vector3d& p_W, double a, double b) {
  const double dx = std::max(std::abs(p_W.x()) - a, 0.0);
  const double dy = std::max(std::abs(p_W.y()) - b, 0.0);
  return std::sqrt(dx * dx + dy * dy + p_W.z() * p_W.z());
}

struct TraceHit {
  double depth = 0.0;  // along the optical axis
  int id = 0;
};

/// Sphere tracing of the scene's signed distance fields along a world-frame ray: independent of
/// the analytic ray casting. nullopt for no hit within 10 m; depth -1 if it did not converge.
std::optional<TraceHit> sphereTrace(const Scene& scene_W, double a, double b,
                                    const Eigen::Vector3d& o_W, const Eigen::Vector3d& d_W) {
  const Eigen::Vector3d unit = d_W.normalized();
  double s = 0.0;
  for (int iteration = 0; iteration < 20000; ++iteration) {
    const Eigen::Vector3d p = o_W + s * unit;
    double best = tableDistance(p, a, b);
    int id = kTableId;
    for (const SceneObject& object : scene_W.objects) {
      const double dist = object.primitive.signedDistance(p);
      if (dist < best) {
        best = dist;
        id = object.id;
      }
    }
    if (best < 1e-8) return TraceHit{s / d_W.norm(), id};
    s += best;
    if (s > 10.0) return std::nullopt;
  }
  return TraceHit{-1.0, 0};
}

TEST(RendererTest, LabelsAndDepthsMatchSphereTracing) {
  SceneBuilder builder(1.0, 0.8);
  const int box = builder.addBoxOnTable(Eigen::Vector3d(0.2, 0.12, 0.08), -0.15, 0.05, 0.4);
  builder.addBoxOn(box, Eigen::Vector3d(0.06, 0.05, 0.1), 0.02, 0.0, -0.3);
  builder.addUprightCylinderOnTable(0.04, 0.15, 0.15, 0.12);
  builder.addLyingCylinderOnTable(0.03, 0.2, 0.1, -0.18, 0.7);
  builder.addSphereOnTable(0.05, 0.25, -0.05);
  // A tilted cylinder leaning in the air (caps and side seen obliquely).
  Eigen::Isometry3d X_WY = Eigen::Isometry3d::Identity();
  X_WY.linear() = Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  X_WY.translation() = Eigen::Vector3d(-0.25, -0.2, 0.12);
  builder.addCylinder(0.035, 0.12, X_WY);
  const Scene& scene_W = builder.scene();

  const Eigen::Isometry3d X_WC =
      lookAt(Eigen::Vector3d(-0.6, -0.5, 0.7), Eigen::Vector3d(0.0, 0.0, 0.05));
  RenderOptions options = exactOptions();
  options.min_depth = 0.0;
  options.max_incidence_deg = 90.0;
  Rng rng(0);
  const CameraIntrinsics intrinsics;
  const PointCloud cloud = renderScene(scene_W, X_WC, intrinsics, options, rng);

  int compared = 0, mismatched = 0, unconverged = 0, table = 0, objects = 0, empty = 0;
  for (int v = 0; v < 480; v += 3) {
    for (int u = 0; u < 640; u += 3) {
      const std::size_t i = static_cast<std::size_t>(v) * 640 + u;
      const Eigen::Vector3d d_W = X_WC.linear() * intrinsics.rayDirection(u, v);
      const std::optional<TraceHit> trace = sphereTrace(scene_W, 0.5, 0.4, X_WC.translation(), d_W);
      if (trace && trace->depth < 0.0) {
        ++unconverged;  // grazing ray
        continue;
      }
      ++compared;
      const std::uint32_t expected_label = trace ? mosdLabel(trace->id) : 0u;
      if (cloud.labels[i] != expected_label) {
        ++mismatched;
        continue;
      }
      if (!trace) {
        ++empty;
        EXPECT_TRUE(std::isnan(cloud.points[i].z()));
        continue;
      }
      (trace->id == kTableId ? table : objects)++;
      EXPECT_NEAR(cloud.points[i].z(), trace->depth, 1e-5) << u << "," << v;
      EXPECT_EQ(cloud.colors[i], objectColor(trace->id));
    }
  }
  EXPECT_LE(mismatched, 3) << "of " << compared;
  EXPECT_LE(unconverged, 10);
  EXPECT_GT(objects, 2000);
  EXPECT_GT(table, 5000);
  EXPECT_GT(empty, 100);  // the view reaches past the table's edge
  // Every object is seen.
  for (const SceneObject& object : scene_W.objects) {
    const std::uint32_t label = mosdLabel(object.id);
    EXPECT_TRUE(std::find(cloud.labels.begin(), cloud.labels.end(), label) != cloud.labels.end())
        << "object " << object.id;
  }
}

TEST(RendererTest, NearBoxOccludesFarBox) {
  const Eigen::Vector3d eye(-1.0, 0.0, 0.3);
  const Eigen::Vector3d far_center(0.3, 0.0, 0.15);
  const Eigen::Vector3d through = eye + 0.5 * (far_center - eye);  // (-0.35, 0, 0.225)
  SceneBuilder with_near(3.0, 3.0);
  const int far_id = with_near.addBoxOnTable(Eigen::Vector3d(0.3, 0.3, 0.3), 0.3, 0.0);
  const int near_id = with_near.addBoxOnTable(Eigen::Vector3d(0.1, 0.1, 0.3), -0.35, 0.0);
  SceneBuilder alone(3.0, 3.0);
  ASSERT_EQ(alone.addBoxOnTable(Eigen::Vector3d(0.3, 0.3, 0.3), 0.3, 0.0), far_id);

  const Eigen::Isometry3d X_WC = lookAt(eye, Eigen::Vector3d(0.3, 0.0, 0.1));
  const CameraIntrinsics intrinsics;
  RenderOptions options = exactOptions();
  options.min_depth = 0.0;
  const PointCloud both = renderScene(with_near.scene(), X_WC, intrinsics, options);
  const PointCloud solo = renderScene(alone.scene(), X_WC, intrinsics, options);

  const Eigen::Vector2d uv = intrinsics.project(X_WC.inverse() * through);
  const std::size_t i = static_cast<std::size_t>(std::lround(uv.y())) * 640 + std::lround(uv.x());
  EXPECT_EQ(both.labels[i], mosdLabel(near_id));
  EXPECT_EQ(solo.labels[i], mosdLabel(far_id));
  EXPECT_LT(both.points[i].z(), solo.points[i].z());

  std::size_t far_both = 0, far_solo = 0;
  for (std::size_t k = 0; k < both.labels.size(); ++k) {
    if (both.labels[k] == mosdLabel(far_id)) {
      ++far_both;
      EXPECT_EQ(solo.labels[k], mosdLabel(far_id));  // occlusion only hides
      EXPECT_FLOAT_EQ(both.points[k].z(), solo.points[k].z());
    }
    if (solo.labels[k] == mosdLabel(far_id)) ++far_solo;
  }
  EXPECT_GT(far_both, 1000u);
  EXPECT_LT(far_both + 500, far_solo);  // a good part of the far box is hidden
}

bool sameCloud(const PointCloud& a, const PointCloud& b) {
  return a.points.size() == b.points.size() && a.labels == b.labels && a.colors == b.colors &&
         std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(a.points[0])) == 0;
}

TEST(RendererTest, DeterministicBySeed) {
  SceneBuilder builder;
  builder.addBoxOnTable(Eigen::Vector3d(0.1, 0.2, 0.1), 0.0, 0.0, 0.3);
  builder.addSphereOnTable(0.04, 0.2, 0.1);
  const Eigen::Isometry3d X_WC = lookAt(Eigen::Vector3d(-0.5, 0.3, 0.8), Eigen::Vector3d::Zero());
  RenderOptions options;
  options.seed = 42;
  const PointCloud a = renderScene(builder.scene(), X_WC, CameraIntrinsics{}, options);
  const PointCloud b = renderScene(builder.scene(), X_WC, CameraIntrinsics{}, options);
  EXPECT_TRUE(sameCloud(a, b));
  Rng rng(42);
  EXPECT_TRUE(sameCloud(a, renderScene(builder.scene(), X_WC, CameraIntrinsics{}, options, rng)));
  options.seed = 43;
  const PointCloud c = renderScene(builder.scene(), X_WC, CameraIntrinsics{}, options);
  EXPECT_EQ(a.labels, c.labels);  // the noise never moves a point off its pixel
  EXPECT_FALSE(sameCloud(a, c));
  EXPECT_EQ(a.width, 640u);
  EXPECT_EQ(a.height, 480u);
  EXPECT_TRUE(a.isOrganized());
}

TEST(RendererTest, CameraFrameSceneAndLookAt) {
  SceneBuilder builder;
  builder.addSphereOnTable(0.05, 0.1, 0.0);
  const Eigen::Isometry3d X_WC = lookAt(Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d::Zero());
  EXPECT_TRUE(X_WC.linear().isUnitary(1e-12));
  EXPECT_NEAR(X_WC.linear().determinant(), 1.0, 1e-12);
  const Scene scene_C = toCameraFrame(builder.scene(), X_WC);
  EXPECT_TRUE(scene_C.table.normal.isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  EXPECT_NEAR(scene_C.table.offset, 1.0, 1e-12);
  EXPECT_TRUE(scene_C.gravity.isApprox(Eigen::Vector3d(0, 0, 9.81), 1e-12));
  EXPECT_NEAR(scene_C.objects[0].primitive.center().z(), 0.95, 1e-12);
  // Oblique: image down (camera y) points against world up; z towards the target.
  const Eigen::Isometry3d X = lookAt(Eigen::Vector3d(-0.8, 0.2, 0.9), Eigen::Vector3d(0, 0, 0));
  EXPECT_LT(X.linear().col(1).dot(Eigen::Vector3d::UnitZ()), 0.0);
  EXPECT_NEAR(X.linear().col(1).dot(Eigen::Vector3d::UnitZ()),
              -std::sqrt(1.0 - std::pow(X.linear().col(2).z(), 2)), 1e-12);
  EXPECT_TRUE((X.inverse() * Eigen::Vector3d::Zero()).head<2>().isZero(1e-12));
  EXPECT_THROW(lookAt(Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones()), InputError);
}

TEST(RendererTest, RejectsBadInput) {
  SceneBuilder builder;
  builder.addSphereOnTable(0.05, 0.0, 0.0);
  const Eigen::Isometry3d X_WC = lookAt(Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d::Zero());
  std::string why;
  RenderOptions options;
  EXPECT_TRUE(options.isValid(&why));
  options.min_depth = 5.0;
  EXPECT_FALSE(options.isValid(&why));
  EXPECT_NE(why.find("min_depth"), std::string::npos);
  EXPECT_THROW(renderScene(builder.scene(), X_WC, CameraIntrinsics{}, options), InputError);
  CameraIntrinsics intrinsics;
  intrinsics.fx = 0.0;
  EXPECT_FALSE(intrinsics.isValid(&why));
  EXPECT_THROW(renderScene(builder.scene(), X_WC, intrinsics, RenderOptions{}), InputError);
  Scene duplicate = builder.scene();
  duplicate.objects.push_back(duplicate.objects[0]);
  EXPECT_THROW(renderScene(duplicate, X_WC, CameraIntrinsics{}, RenderOptions{}), InputError);
  EXPECT_THROW(SceneBuilder(0.0, 1.0), InputError);
  EXPECT_THROW(builder.addBoxOn(99, Eigen::Vector3d::Ones()), InputError);
}

}  // namespace
}  // namespace cairn::synthetic
