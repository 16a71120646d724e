// Re-perception's test of unchanged points (cairn/pipeline/reperception.h) at an object's
// silhouette: pixels that flip at the border are the sensor's noise, a strip the removal
// uncovered is a change. Flat squares of points on an organized 640 x 480 cloud.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>

#include "cairn/core/error.h"
#include "cairn/pipeline/reperception.h"

namespace cairn::pipeline {
namespace {

constexpr int kWidth = 640, kHeight = 480;

// A scene with one object (id 1) on the pixels `pixels`, 1 m away, facing the camera.
perception::PointCloudScene sceneOf(const std::set<std::pair<int, int>>& pixels) {
  perception::PointCloudScene s;
  s.cloud.width = kWidth;
  s.cloud.height = kHeight;
  const float nan = std::nanf("");
  s.cloud.points.assign(static_cast<std::size_t>(kWidth) * kHeight, Eigen::Vector3f(nan, nan, nan));
  perception::ObjectPoints o;
  o.id = 1;
  for (const auto& [u, v] : pixels) {
    const Eigen::Vector3f p((u - 319.5f) / 525.0f, (v - 239.5f) / 525.0f, 1.0f);
    const std::int64_t px = static_cast<std::int64_t>(v) * kWidth + u;
    s.cloud.points[static_cast<std::size_t>(px)] = p;
    o.points.push_back(p);
    o.pixel.push_back(px);
  }
  s.objects.push_back(o);
  return s;
}

std::set<std::pair<int, int>> square(int u0, int v0, int n) {
  std::set<std::pair<int, int>> s;
  for (int v = v0; v < v0 + n; ++v)
    for (int u = u0; u < u0 + n; ++u) s.insert({u, v});
  return s;
}

// Whether refit keeps object 1's fit when its pixels go from `before` to `now`.
bool kept(const std::set<std::pair<int, int>>& before, const std::set<std::pair<int, int>>& now,
          int silhouette_pixels) {
  const perception::PointCloudScene a = sceneOf(before), b = sceneOf(now);
  perception::ProbabilisticScene previous;
  previous.table = a.table;
  previous.gravity = a.gravity;
  perception::ObjectDistribution d;
  d.id = 1;
  d.fit = false;
  d.problem = "the previous fit";
  previous.objects.push_back(d);
  ReperceptionOptions reuse;
  reuse.silhouette_pixels = silhouette_pixels;
  PipelineOptions options;
  options.fit.iterations = 20;
  ReperceptionReport report;
  const perception::ProbabilisticScene out = refit(b, a, previous, options, reuse, &report);
  EXPECT_EQ(report.kept.size() + report.refitted.size(), 1u);
  return report.kept == std::vector<int>{1} && out.objects.at(0).problem == "the previous fit";
}

TEST(ReperceptionSilhouetteTest, BorderNoiseIsNotAChangeButAnUncoveredStripIs) {
  const std::set<std::pair<int, int>> before = square(300, 200, 30);  // 900 pixels
  // 24 border pixels of the square lost and 24 gained just outside it (5 % of the union).
  std::set<std::pair<int, int>> noisy = before;
  for (int k = 0; k < 24; ++k) {
    noisy.erase({300 + k, 200});   // top row
    noisy.insert({300 + k, 230});  // a pixel below the bottom row
  }
  EXPECT_TRUE(kept(before, before, 1));
  EXPECT_TRUE(kept(before, noisy, 1));
  EXPECT_FALSE(kept(before, noisy, 0));  // without the tolerance: overlap 0.95 < 0.98
  // A strip 3 pixels wide uncovered along one side: only its inner row touches the square.
  std::set<std::pair<int, int>> uncovered = before;
  for (int v = 200; v < 230; ++v)
    for (int u = 330; u < 333; ++u) uncovered.insert({u, v});
  EXPECT_FALSE(kept(before, uncovered, 1));
  EXPECT_TRUE(kept(before, uncovered, 3));  // a tolerance as wide as the strip hides it

  ReperceptionOptions bad;
  bad.silhouette_pixels = -1;
  std::string why;
  EXPECT_FALSE(bad.isValid(&why));
  EXPECT_NE(why.find("silhouette_pixels"), std::string::npos);
}

}  // namespace
}  // namespace cairn::pipeline
