#include "cairn/report/camera_image.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "cairn/core/error.h"

namespace cairn::report {
namespace {

// Least squares of y = a x + b; false when x does not vary.
struct LineFit {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  void add(double x, double y) {
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  bool solve(double* a, double* b) const {
    const double det = n * sxx - sx * sx;
    if (n < 2 || !(det > 1e-12 * std::max(1.0, n * sxx))) return false;
    *a = (n * sxy - sx * sy) / det;
    *b = (sy - *a * sx) / n;
    return std::isfinite(*a) && std::isfinite(*b) && *a > 0;
  }
};

std::uint8_t luminance(std::uint32_t rgb) {
  const double r = (rgb >> 16) & 0xff, g = (rgb >> 8) & 0xff, b = rgb & 0xff;
  return static_cast<std::uint8_t>(std::lround(0.299 * r + 0.587 * g + 0.114 * b));
}

}  // namespace

bool CameraImageOptions::isValid(std::string* why) const {
  if (step < 1 || step > 64) {
    if (why) *why = "step must be in [1, 64] (got " + std::to_string(step) + ")";
    return false;
  }
  return true;
}

CameraImage cameraImageOf(const perception::PointCloudScene& scene,
                          const CameraImageOptions& options) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("camera image options: " + why);
  const PointCloud& cloud = scene.cloud;
  const bool colours = cloud.colors.size() == cloud.points.size();
  CameraImage image;
  // Pixel code of every object point, by the index into the cloud.
  std::unordered_map<std::int64_t, std::uint8_t> code_of_pixel;
  std::vector<std::pair<Eigen::Vector3f, std::uint8_t>> loose;  // unorganized: point and code
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const perception::ObjectPoints& o = scene.objects[k];
    image.objects.push_back(o.id);
    const std::uint8_t code =
        static_cast<std::uint8_t>(std::min<std::size_t>(CameraImage::kFirstObject + k, 255));
    for (std::size_t i = 0; i < o.points.size(); ++i) {
      const std::int64_t pixel = i < o.pixel.size() ? o.pixel[i] : -1;
      if (pixel >= 0) {
        code_of_pixel[pixel] = code;
      } else {
        loose.emplace_back(o.points[i], code);
      }
    }
  }

  ViewIntrinsics& in = image.intrinsics;
  const bool organized = cloud.isOrganized() && cloud.width > 0 &&
                         cloud.points.size() == std::size_t{cloud.width} * cloud.height;
  float z_min = std::numeric_limits<float>::infinity(), z_max = 0;
  for (const Eigen::Vector3f& p : cloud.points) {
    if (p.allFinite() && p.z() > 0) {
      z_min = std::min(z_min, p.z());
      z_max = std::max(z_max, p.z());
    }
  }
  auto depthGrey = [&](float z) {
    const float span = std::max(z_max - z_min, 1e-6f);
    return static_cast<std::uint8_t>(std::lround(235.0 - 175.0 * (z - z_min) / span));
  };
  const int step = options.step;
  if (organized) {
    LineFit fu, fv;
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      const Eigen::Vector3f& p = cloud.points[i];
      if (!p.allFinite() || p.z() <= 0) continue;
      fu.add(p.x() / p.z(), static_cast<double>(i % cloud.width));
      fv.add(p.y() / p.z(), static_cast<double>(i / cloud.width));
    }
    throwInputErrorUnless(fu.solve(&in.fx, &in.cx) && fv.solve(&in.fy, &in.cy),
                          scene.source + ": the organized cloud's pixel layout gives no camera "
                                         "(too few points in distinct rows and columns)");
    in.fitted = true;
    in.width = static_cast<int>(cloud.width);
    in.height = static_cast<int>(cloud.height);
  }
  // The image at the reduced resolution: pixel (u, v) there is (u * step, v * step) here.
  const int w = (in.width + step - 1) / step, h = (in.height + step - 1) / step;
  image.object.assign(static_cast<std::size_t>(w) * h, CameraImage::kNoPoint);
  image.grey.assign(image.object.size(), 0);
  if (organized) {
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const std::int64_t i = static_cast<std::int64_t>(v) * step * cloud.width + u * step;
        const Eigen::Vector3f& p = cloud.points[static_cast<std::size_t>(i)];
        if (!p.allFinite()) continue;
        const auto it = code_of_pixel.find(i);
        const std::size_t o = static_cast<std::size_t>(v) * w + u;
        image.object[o] = it == code_of_pixel.end() ? CameraImage::kOther : it->second;
        image.grey[o] = colours ? luminance(cloud.colors[static_cast<std::size_t>(i)])
                                : depthGrey(p.z());
        ++image.points;
      }
    }
  } else {
    // Project every finite point; the nearest wins a pixel. Object points override the cloud's
    // own point at the same place (they are the same points).
    std::vector<float> depth(image.object.size(), std::numeric_limits<float>::infinity());
    auto splat = [&](const Eigen::Vector3f& p, std::uint8_t code, std::uint8_t grey) {
      if (!p.allFinite() || p.z() <= 0) return;
      const double u = (in.fx * p.x() / p.z() + in.cx) / step;
      const double v = (in.fy * p.y() / p.z() + in.cy) / step;
      const long iu = std::lround(u), iv = std::lround(v);
      if (iu < 0 || iv < 0 || iu >= w || iv >= h) return;
      const std::size_t o = static_cast<std::size_t>(iv) * w + iu;
      if (p.z() > depth[o] + 1e-4f) return;
      if (image.object[o] == CameraImage::kNoPoint) ++image.points;
      depth[o] = std::min(depth[o], p.z());
      image.object[o] = code;
      image.grey[o] = grey;
    };
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      splat(cloud.points[i], CameraImage::kOther,
            colours ? luminance(cloud.colors[i]) : depthGrey(cloud.points[i].z()));
    }
    for (const auto& [p, code] : loose) splat(p, code, depthGrey(p.z()));
  }
  // The intrinsics of the reduced image.
  in.fx /= step;
  in.fy /= step;
  in.cx /= step;
  in.cy /= step;
  in.width = w;
  in.height = h;
  return image;
}

}  // namespace cairn::report
