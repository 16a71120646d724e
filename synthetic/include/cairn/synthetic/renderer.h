#pragma once
/// @file
/// A Kinect-like depth renderer: one exact ray per pixel through the scene (see ray_cast.h), the
/// measured depth perturbed by the sensor's axial noise and quantized like Kinect disparity.
///
/// Sensor model (Kinect v1):
///   - Axial noise (Nguyen, Izadi, Lovell 2012, "Modeling Kinect sensor noise for improved 3D
///     reconstruction and tracking"): the depth z (m, along the optical axis) gets Gaussian noise
///     of standard deviation
///         sigma(z, theta) = 0.0012 + 0.0019 (z - 0.4)^2 + [0.0001 / sqrt(z)] theta^2 / (pi/2 -
///         theta)^2
///     where theta is the angle between the ray and the surface normal; the bracketed incidence
///     term is optional (`incidence_noise`) and negligible below about 60 degrees. The point moves
///     along its pixel's ray: p_C = z' * (x_n, y_n, 1) with (x_n, y_n) the normalized pixel
///     coordinates, so the noise is along the ray, as for a triangulating sensor.
///   - Quantization: Kinect measures disparity in 1/8 pixel steps; depth is inversely
///     proportional to disparity, so the measured inverse depth is a multiple of a constant step
///     k: z_q = 1 / (k * round(1 / (k z))). The depth step is then q(z) ~= k z^2; with the default
///     k = 2.85e-3 1/m (focal 580 px, baseline 7.5 cm, 1/8 px: k = 1 / (580 * 0.075 * 8))
///     q(1 m) = 2.85 mm and q(2 m) = 11.4 mm. Noise is added before quantization, as in the
///     sensor (disparity is matched, then rounded).
///   - Range: depths outside [min_depth, max_depth] and surfaces seen at more than
///     `max_incidence_deg` are missing data (NaN), as on the real sensor.
/// Not modelled: lateral noise, missing data at depth discontinuities, the IR shadow.
///
/// Output: an organized width x height cloud in the camera frame C (x right, y down, z forward),
/// row-major (index = v * width + u), NaN points where nothing was measured. Labels follow the
/// mOSD scheme: 0 no data, 1 the table, 10 * id for object id (ids >= 2). Colours are one flat
/// colour per object (a fixed palette by id) and a grey table; 0 for no data.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>

#include "cairn/core/point_cloud.h"
#include "cairn/core/random.h"
#include "cairn/core/scene.h"
#include "cairn/synthetic/camera.h"

namespace cairn::synthetic {

/// Options of renderScene.
struct RenderOptions {
  bool noise = true;                ///< add the axial noise sigma(z, theta)
  bool incidence_noise = true;      ///< include the incidence-angle term of sigma (with `noise`)
  bool quantize = true;             ///< quantize depth like Kinect disparity
  double noise_a = 0.0012;          ///< m, constant term of sigma
  double noise_b = 0.0019;          ///< 1/m, quadratic coefficient of sigma
  double noise_z0 = 0.4;            ///< m, depth of the minimum of sigma
  double quantization_k = 2.85e-3;  ///< 1/m, inverse-depth step (depth step ~= k z^2)
  double min_depth = 0.4;           ///< m, nearer surfaces are not measured (Kinect: ~0.4-0.5 m)
  double max_depth = 4.5;           ///< m, farther surfaces are not measured
  double max_incidence_deg = 85.0;  ///< surfaces seen more obliquely than this are not measured
  std::uint64_t seed = 0;  ///< seed used by the overload of renderScene without a generator

  /// True when the coefficients are finite and non-negative, k > 0, 0 <= min_depth < max_depth
  /// and 0 < max_incidence_deg <= 90; otherwise false with the reason in `why` (may be null).
  bool isValid(std::string* why) const;
};

/// Standard deviation of the axial noise, m, at depth z (m) and incidence angle theta (rad) under
/// `options` (0 when options.noise is false).
double axialNoiseSigma(double z, double theta, const RenderOptions& options);

/// The depth z (m, > 0) quantized like Kinect disparity with inverse-depth step k (1/m).
double quantizeDepth(double z, double k);

/// The mOSD label of an object id (10 * id) or of the table (kTableId -> 1).
std::uint32_t mosdLabel(int id);

/// The flat colour (0x00RRGGBB) the renderer gives object `id` (the table: a grey).
std::uint32_t objectColor(int id);

/// Renders `scene_W` (world frame) seen by a camera at pose X_WC with `intrinsics`, drawing
/// noise from `rng` (pixels in row-major order, so the same generator state gives the same
/// cloud). See the file comment for the model and the output.
/// @throws InputError if the intrinsics or options are invalid, a primitive or the table is
///         unusable, or two objects share an id.
PointCloud renderScene(const Scene& scene_W, const Eigen::Isometry3d& X_WC,
                       const CameraIntrinsics& intrinsics, const RenderOptions& options, Rng& rng);

/// renderScene with a generator seeded from options.seed.
PointCloud renderScene(const Scene& scene_W, const Eigen::Isometry3d& X_WC,
                       const CameraIntrinsics& intrinsics, const RenderOptions& options);

}  // namespace cairn::synthetic
