#include "cairn/pipeline/reperception.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "cairn/core/error.h"
#include "cairn/perception/depth_image.h"
#include "cairn/pipeline/pipeline.h"

namespace cairn::pipeline {
namespace {

/// An object's points by pixel: (pixel, point index) in ascending pixel order.
using PixelIndex = std::vector<std::pair<std::int64_t, std::size_t>>;

/// The point of `pixel` in `o` (indexed by `at`), or null.
const Eigen::Vector3f* pointAt(const perception::ObjectPoints& o, const PixelIndex& at,
                               std::int64_t pixel) {
  const auto it = std::lower_bound(at.begin(), at.end(), std::make_pair(pixel, std::size_t{0}));
  return it != at.end() && it->first == pixel ? &o.points[it->second] : nullptr;
}

/// The incidence angle (rad) of the surface at point `p` of pixel `pixel`, from the points of
/// its right (or else left) and lower (or else upper) neighbour pixels in `o` (organized clouds
/// `width` wide; at the object's silhouette one side is missing); 0 when both of a pair are.
double incidence(const Eigen::Vector3f& p, std::int64_t pixel, std::int64_t width,
                 const perception::ObjectPoints& o, const PixelIndex& at) {
  if (width <= 0) return 0.0;
  const Eigen::Vector3f* across = pointAt(o, at, pixel + 1);
  if (!across && pixel % width > 0) across = pointAt(o, at, pixel - 1);
  const Eigen::Vector3f* down = pointAt(o, at, pixel + width);
  if (!down) down = pointAt(o, at, pixel - width);
  if (!across || !down) return 0.0;
  const Eigen::Vector3d n = (*across - p).cast<double>().cross((*down - p).cast<double>());
  const double norm = n.norm() * static_cast<double>(p.norm());
  if (!(norm > 0.0)) return 0.0;
  return std::acos(std::min(1.0, std::abs(n.dot(p.cast<double>())) / norm));
}

/// Whether a pixel within `r` pixels (in both directions) of `pixel` is in `set` (ascending).
bool within(const std::vector<std::int64_t>& set, std::int64_t pixel, std::int64_t width,
            std::int64_t r) {
  const std::int64_t u = pixel % width;
  for (std::int64_t dv = -r; dv <= r; ++dv) {
    const std::int64_t row = pixel + dv * width;
    const auto lo = std::lower_bound(set.begin(), set.end(), row - std::min(r, u));
    if (lo != set.end() && *lo <= row + std::min(r, width - 1 - u)) return true;
  }
  return false;
}

/// Nearly the same pixels, and nearly all common pixels' depths within the noise bound (the
/// Kinect's axial noise at the surface's incidence, from the previous points' neighbours). A
/// pixel of one set only that lies within silhouette_pixels of the other set is the silhouette's
/// noise, not a change.
bool unchanged(const perception::ObjectPoints& now, const perception::ObjectPoints& before,
               std::int64_t width, const ReperceptionOptions& o) {
  PixelIndex at;  // sorted; loaders list pixels in ascending order already
  at.reserve(before.points.size());
  for (std::size_t i = 0; i < before.points.size(); ++i) {
    if (before.pixel[i] < 0) return false;  // unorganized: no pixel to compare by
    at.emplace_back(before.pixel[i], i);
  }
  if (!std::is_sorted(at.begin(), at.end())) std::sort(at.begin(), at.end());
  std::size_t common = 0, agree = 0;
  for (std::size_t i = 0; i < now.points.size(); ++i) {
    const Eigen::Vector3f* p0 = pointAt(before, at, now.pixel[i]);
    if (!p0) continue;
    ++common;
    const double z0 = p0->z(), z1 = now.points[i].z();
    const double theta = incidence(*p0, now.pixel[i], width, before, at);
    const double bound = o.noise_sigmas * std::sqrt(2.0) * perception::kinectAxialNoise(z0, theta) +
                         2.0 * o.quantization_k * z0 * z0;
    agree += std::abs(z1 - z0) <= bound ? 1 : 0;
  }
  const std::size_t all = now.points.size() + before.points.size() - common;
  std::size_t same = common;  // common pixels and the silhouette's noise
  if (o.silhouette_pixels > 0 && width > 0 && common < all) {
    std::vector<std::int64_t> now_px = now.pixel, before_px;
    std::sort(now_px.begin(), now_px.end());
    before_px.reserve(at.size());
    for (const auto& [px, i] : at) before_px.push_back(px);
    const auto noise = [&](const std::vector<std::int64_t>& mine,
                           const std::vector<std::int64_t>& other) {
      for (std::int64_t px : mine) {
        if (px < 0) continue;
        if (!std::binary_search(other.begin(), other.end(), px) &&
            within(other, px, width, o.silhouette_pixels))
          ++same;
      }
    };
    noise(now_px, before_px);
    noise(before_px, now_px);
  }
  return all > 0 && static_cast<double>(same) >= o.min_pixel_overlap * static_cast<double>(all) &&
         static_cast<double>(agree) >= o.min_depth_agreement * static_cast<double>(common);
}

}  // namespace

bool ReperceptionOptions::isValid(std::string* why) const {
  if (!(noise_sigmas > 0.0) || !std::isfinite(noise_sigmas)) {
    if (why) *why = "noise_sigmas must be positive and finite";
    return false;
  }
  if (!(min_pixel_overlap > 0.0 && min_pixel_overlap <= 1.0) ||
      !(min_depth_agreement > 0.0 && min_depth_agreement <= 1.0)) {
    if (why) *why = "min_pixel_overlap and min_depth_agreement must be in (0, 1]";
    return false;
  }
  if (!(neighbour_distance >= 0.0) || !std::isfinite(neighbour_distance)) {
    if (why) *why = "neighbour_distance must be >= 0 and finite";
    return false;
  }
  if (silhouette_pixels < 0 || silhouette_pixels > 16) {
    if (why) *why = "silhouette_pixels must be in [0, 16]";
    return false;
  }
  if (!(quantization_k >= 0.0) || !std::isfinite(quantization_k)) {
    if (why) *why = "quantization_k must be >= 0 and finite";
    return false;
  }
  if (!(min_table_inliers > 0.0 && min_table_inliers <= 1.0)) {
    if (why) *why = "min_table_inliers must be in (0, 1]";
    return false;
  }
  if (!(table_tolerance >= 0.0) || !std::isfinite(table_tolerance)) {
    if (why) *why = "table_tolerance must be >= 0 and finite";
    return false;
  }
  return true;
}

perception::ProbabilisticScene refit(const perception::PointCloudScene& cloud,
                                     const perception::PointCloudScene& previous_cloud,
                                     const perception::ProbabilisticScene& previous,
                                     const PipelineOptions& options,
                                     const ReperceptionOptions& reuse, ReperceptionReport* report,
                                     const perception::FitMemory* previous_memory,
                                     perception::FitMemory* memory) {
  std::string why;
  if (!reuse.isValid(&why)) throw InputError("reperception options: " + why);
  std::map<int, const perception::ObjectPoints*> before;
  for (const perception::ObjectPoints& o : previous_cloud.objects) before[o.id] = &o;
  std::map<int, const perception::ObjectDistribution*> fitted;
  for (const perception::ObjectDistribution& o : previous.objects) fitted[o.id] = &o;

  const std::int64_t width = cloud.cloud.isOrganized() ? cloud.cloud.width : 0;
  const std::int64_t height = cloud.cloud.isOrganized() ? cloud.cloud.height : 0;
  // Objects whose own points did not change.
  std::map<int, bool> same;
  for (const perception::ObjectPoints& o : cloud.objects) {
    const auto b = before.find(o.id);
    same[o.id] = b != before.end() && fitted.count(o.id) > 0 && unchanged(o, *b->second, width, reuse);
  }
  // Changed pixels: those of objects that changed, now or before, and of objects gone; counted
  // by an integral image over their bounding box [bu0, bu1) x [bv0, bv1) (every changed pixel
  // lies in it, so a rectangle's count is that of its part in the box).
  std::vector<std::int64_t> changed_pixels;
  const auto mark = [&](const perception::ObjectPoints& o) {
    for (std::int64_t px : o.pixel) {
      if (px >= 0 && px < width * height) changed_pixels.push_back(px);
    }
  };
  if (width > 0 && height > 0) {
    for (const perception::ObjectPoints& o : cloud.objects) {
      if (!same[o.id]) mark(o);
    }
    for (const perception::ObjectPoints& o : previous_cloud.objects) {
      const auto it = same.find(o.id);
      if (it == same.end() || !it->second) mark(o);
    }
  }
  std::int64_t bu0 = width, bv0 = height, bu1 = 0, bv1 = 0;
  for (std::int64_t px : changed_pixels) {
    bu0 = std::min(bu0, px % width), bu1 = std::max(bu1, px % width + 1);
    bv0 = std::min(bv0, px / width), bv1 = std::max(bv1, px / width + 1);
  }
  const std::int64_t bw = std::max<std::int64_t>(0, bu1 - bu0);
  const std::int64_t bh = std::max<std::int64_t>(0, bv1 - bv0);
  std::vector<std::uint32_t> changed;  // integral image of the box's mask, (bw+1) x (bh+1)
  if (!changed_pixels.empty()) {
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(bw * bh), 0);
    for (std::int64_t px : changed_pixels) {
      mask[static_cast<std::size_t>((px / width - bv0) * bw + px % width - bu0)] = 1;
    }
    changed.assign(static_cast<std::size_t>((bw + 1) * (bh + 1)), 0);
    for (std::int64_t v = 0; v < bh; ++v) {
      std::uint32_t row = 0;
      for (std::int64_t u = 0; u < bw; ++u) {
        row += mask[static_cast<std::size_t>(v * bw + u)];
        changed[static_cast<std::size_t>((v + 1) * (bw + 1) + u + 1)] =
            changed[static_cast<std::size_t>(v * (bw + 1) + u + 1)] + row;
      }
    }
  }
  // Whether a changed pixel lies within the neighbourhood distance of one of o's pixels: its
  // hidden extents may have been bounded by what changed there (an obstacle taken away, space
  // seen free). Pixel radius from the Kinect's focal length (525 px at 640 wide) at o's depth.
  const auto nearChange = [&](const perception::ObjectPoints& o) {
    if (changed.empty() || o.points.empty()) return false;
    double z = 0.0;
    for (const Eigen::Vector3f& p : o.points) z += p.z();
    z /= static_cast<double>(o.points.size());
    const double fx = 525.0 * static_cast<double>(width) / 640.0;
    const std::int64_t radius = std::clamp<std::int64_t>(
        static_cast<std::int64_t>(std::ceil(fx * reuse.neighbour_distance / std::max(z, 0.1))), 0,
        std::max(width, height));
    const auto at = [&](std::int64_t u, std::int64_t v) {  // box coordinates
      return changed[static_cast<std::size_t>(v * (bw + 1) + u)];
    };
    for (std::int64_t px : o.pixel) {
      if (px < 0) continue;
      const std::int64_t u = px % width, v = px / width;
      const std::int64_t u0 = std::max(bu0, u - radius) - bu0;
      const std::int64_t v0 = std::max(bv0, v - radius) - bv0;
      const std::int64_t u1 = std::min(bu1, u + radius + 1) - bu0;
      const std::int64_t v1 = std::min(bv1, v + radius + 1) - bv0;
      if (u0 >= u1 || v0 >= v1) continue;
      if (at(u1, v1) + at(u0, v0) - at(u0, v1) - at(u1, v0) > 0) return true;
    }
    return false;
  };
  ReperceptionReport r;
  perception::PointCloudScene todo;  // the whole cloud (free space); only the objects to fit
  todo.source = cloud.source;
  todo.table = cloud.table;
  todo.gravity = cloud.gravity;
  todo.cloud = cloud.cloud;
  if (todo.cloud.points.empty()) todo.table_points = cloud.table_points;  // fitScene's free space
  std::map<int, perception::ObjectDistribution> result;
  perception::FitMemory next;
  for (const perception::ObjectPoints& o : cloud.objects) {
    const bool remembered = previous_memory && previous_memory->holds(o.id, options.fit);
    if (same[o.id] && !nearChange(o)) {
      result[o.id] = *fitted.at(o.id);
      r.kept.push_back(o.id);
      if (remembered) next.objects[o.id] = previous_memory->objects.at(o.id);
    } else {
      // Its own points unchanged, a change next to it: completed again from its memory.
      if (same[o.id] && remembered) r.recompleted.push_back(o.id);
      todo.objects.push_back(o);
      r.refitted.push_back(o.id);
    }
  }
  const auto start = std::chrono::steady_clock::now();
  perception::ProbabilisticScene out;
  if (todo.objects.empty()) {
    out.source = cloud.source;
    out.table = cloud.table;
    out.gravity = cloud.gravity;
  } else {
    // The kept objects' observed volumes bound the refitted ones' hidden extents, as in a fresh
    // fit of the whole scene.
    std::vector<Primitive> kept_volumes;
    for (const auto& [id, o] : result) {
      if (o.fit && o.best) kept_volumes.push_back(*o.best);
    }
    std::string why_fit;
    if (!options.fit.isValid(&why_fit)) throw InputError("fitter options: " + why_fit);
    out = perception::fitSceneWithMemory(todo, options.fit, memory ? &next : nullptr,
                                         previous_memory, r.recompleted, kept_volumes);
  }
  r.fit_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (perception::ObjectDistribution& o : out.objects) result[o.id] = std::move(o);
  out.objects.clear();
  for (auto& [id, o] : result) out.objects.push_back(std::move(o));
  if (report) *report = std::move(r);
  if (memory) *memory = std::move(next);
  return out;
}

perception::ProbabilisticScene fitWithMemory(const perception::PointCloudScene& cloud,
                                             const PipelineOptions& options,
                                             perception::FitMemory* memory,
                                             perception::FitSummary* summary) {
  std::string why;
  if (!options.fit.isValid(&why)) throw InputError("fitter options: " + why);
  return perception::fitSceneWithMemory(cloud, options.fit, memory, nullptr, {}, {}, summary);
}

}  // namespace cairn::pipeline
