#pragma once
/// @file
/// The camera view of a scene as an image: which object each pixel shows, and how bright it is.
/// Made from a labelled point cloud (cairn/perception/point_cloud_scene.h). The page builders
/// (scene_report.h, eval_page.h) embed it; the page colours it by object in the browser.
///
/// Frames and units: the cloud is in the camera frame C (x right, y down, z forward), metres;
/// pixel (u, v) = (column, row), pixel centres at integer coordinates.

#include <cstdint>
#include <string>
#include <vector>

#include "cairn/perception/point_cloud_scene.h"

namespace cairn::report {

/// Pinhole intrinsics of the view, pixels. Defaults: the Kinect v1 (640 x 480, f = 525).
struct ViewIntrinsics {
  double fx = 525.0, fy = 525.0;  ///< focal lengths, pixels
  double cx = 319.5, cy = 239.5;  ///< principal point, pixels
  int width = 640, height = 480;  ///< image size, pixels
  /// True when fitted from an organized cloud's pixel layout, false for the defaults.
  bool fitted = false;
};

/// The per-pixel content of the camera view.
struct CameraImage {
  /// What a pixel shows in `object[]`.
  static constexpr std::uint8_t kNoPoint = 0;   ///< no finite point
  static constexpr std::uint8_t kOther = 1;     ///< a point of the table or of no object
  /// Pixels of object `objects[k]` hold 2 + k (objects past 253 share 255).
  static constexpr std::uint8_t kFirstObject = 2;

  ViewIntrinsics intrinsics;
  std::vector<int> objects;           ///< object ids in pixel-code order (code 2 + k)
  std::vector<std::uint8_t> object;   ///< width * height codes, row-major
  std::vector<std::uint8_t> grey;     ///< width * height brightness 0..255 (colour or depth)
  int points = 0;                     ///< pixels that show a point
};

/// Options of cameraImageOf.
struct CameraImageOptions {
  /// Keep every `step`-th pixel in each direction (1: full resolution; 4 makes thumbnails).
  int step = 1;
  /// True when usable (1 <= step <= 64); otherwise false with the reason in `*why` (if set).
  bool isValid(std::string* why) const;
};

/// The camera view of `scene`. An organized cloud is shown pixel for pixel, and its intrinsics
/// are fitted to the pixel layout (least squares of u against x / z and v against y / z over its
/// finite points); an unorganized cloud is projected with the default intrinsics (nearest point
/// wins). Brightness is the points' colour (luminance) or, without colours, their depth.
/// @throws InputError when the options are invalid or the organized cloud's fit is degenerate
///         (fewer than two distinct columns or rows with points).
CameraImage cameraImageOf(const perception::PointCloudScene& scene,
                          const CameraImageOptions& options = {});

}  // namespace cairn::report
