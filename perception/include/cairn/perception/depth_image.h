#pragma once
/// @file
/// What the camera saw, as a depth image: the free-space evidence used to bound the extents of
/// fitted primitives that the points do not determine.
///
/// Frame: the camera frame C (x right, y down, z forward), camera centre at the origin, metres.
/// Pixel (u, v) = (column, row), pixel centres at integer coordinates. Depth is the z coordinate
/// (axial depth, m) of the surface seen through the pixel; NaN where nothing was measured.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cairn/core/table.h"
#include "cairn/perception/point_cloud_scene.h"

namespace cairn::perception {

/// Pinhole intrinsics of a depth camera (defaults: Kinect v1 at 640 x 480).
struct PinholeIntrinsics {
  double fx = 525.0;  ///< focal length along x, pixels
  double fy = 525.0;  ///< focal length along y, pixels
  double cx = 319.5;  ///< principal point column, pixels
  double cy = 239.5;  ///< principal point row, pixels
  int width = 640;    ///< image columns
  int height = 480;   ///< image rows

  /// True when the focal lengths are positive and finite, the principal point is finite and the
  /// image is between 1 and 16384 pixels per side; otherwise false with the reason in `*why`
  /// (if not null).
  bool isValid(std::string* why) const;
};

/// The Kinect v1 axial depth noise model (Nguyen, Izadi, Lovell 2012): the standard deviation
/// at depth z is kBase + kQuadratic (z - kNearest)^2 (m). Its coefficients, for code that
/// evaluates it in bulk.
struct KinectAxialNoise {
  static constexpr double kBase = 0.0012;       ///< m
  static constexpr double kQuadratic = 0.0019;  ///< 1/m
  static constexpr double kNearest = 0.4;       ///< m
};

/// Standard deviation of the Kinect v1 axial depth noise at depth z (m), in m:
/// 0.0012 + 0.0019 (z - 0.4)^2 (KinectAxialNoise).
double kinectAxialNoise(double z);
/// The same with the model's incidence term for a surface seen at angle theta (rad, from its
/// normal; clamped to 85 degrees): + 0.0001 / sqrt(z) theta^2 / (pi/2 - theta)^2.
double kinectAxialNoise(double z, double theta);

/// A depth image with its intrinsics.
class DepthImage {
 public:
  /// An empty image (no pixels): every query answers "unknown".
  DepthImage() = default;
  /// @throws InputError if the intrinsics are invalid or `depth` does not have width x height
  ///         values (row-major, index = v * width + u; NaN or <= 0 for no data).
  DepthImage(const PinholeIntrinsics& intrinsics, std::vector<float> depth);

  /// The depth image of a cloud in frame C. An organized cloud keeps its pixels; its intrinsics
  /// are fitted to the points (least squares of u against x/z and v against y/z) and fall back to
  /// the Kinect defaults (principal point at the image centre) when the fit is poor. An
  /// unorganized cloud is projected with `unorganized` (default: Kinect v1), keeping the nearest
  /// point per pixel. Non-finite points are no data.
  static DepthImage fromCloud(const PointCloud& cloud,
                              const PinholeIntrinsics& unorganized = PinholeIntrinsics{});
  /// The nearest of `points_C` per pixel (no data elsewhere).
  static DepthImage fromPoints(const std::vector<Eigen::Vector3f>& points_C,
                               const PinholeIntrinsics& intrinsics);

  /// Fills the pixels without data whose ray meets `table`'s plane in front of the camera inside
  /// its hull (unbounded when the hull is empty) with the depth of that intersection.
  void fillWithTable(const Table& table);

  /// True when the image has no pixels.
  bool empty() const { return depth_.empty(); }
  /// The intrinsics.
  const PinholeIntrinsics& intrinsics() const { return intrinsics_; }
  /// Depth at pixel (u, v), m; NaN when outside the image or no data.
  double depth(int u, int v) const;
  /// The pixels' depths (m), row-major (index v * width + u; NaN for no data), or null when the
  /// image is empty: depth(u, v) without the bounds check, for callers that clamp (u, v).
  const float* data() const { return depth_.empty() ? nullptr : depth_.data(); }
  /// The pixel p_C (m, frame C) projects to, rounded; false when p_C is not in front of the
  /// camera or projects outside the image.
  bool project(const Eigen::Vector3d& p_C, int* u, int* v) const;
  /// The depth observed along the ray through p_C, m; NaN when unknown.
  double observedDepth(const Eigen::Vector3d& p_C) const;
  /// Number of pixels with data.
  int validPixels() const;

 private:
  PinholeIntrinsics intrinsics_;
  std::vector<float> depth_;
};

}  // namespace cairn::perception
