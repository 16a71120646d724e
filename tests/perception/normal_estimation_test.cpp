// Surface normals from radius neighbourhoods (the cell grid) and from k nearest neighbours (PCL).
#include "normal_estimation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace cairn::perception::detail {
namespace {

// A tilted plane patch 1 m in front of the camera, 2 mm grid, 0.3 mm noise along its normal.
std::vector<Eigen::Vector3f> planePatch(const Eigen::Vector3d& normal, std::mt19937& rng) {
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  std::normal_distribution<double> noise(0.0, 0.0003);
  std::vector<Eigen::Vector3f> points;
  for (int i = -25; i <= 25; ++i)
    for (int j = -25; j <= 25; ++j)
      points.push_back((Eigen::Vector3d(0.1, -0.05, 1.0) + 0.002 * i * u + 0.002 * j * v +
                        noise(rng) * n)
                           .cast<float>());
  return points;
}

TEST(NormalEstimation, PlaneNormalsPointTowardsTheCamera) {
  std::mt19937 rng(3);
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.3, -1.0).normalized();  // faces the camera
  for (const Eigen::Vector3d& given : {n, Eigen::Vector3d(-n)}) {
    const std::vector<Eigen::Vector3f> points = planePatch(given, rng);
    const std::vector<int> query = {0, 1300, 2600};
    for (int neighbors : {0, 80}) {
      const std::vector<PointNormal> out = estimateNormals(points, query, 0.015, neighbors);
      ASSERT_EQ(out.size(), query.size());
      for (const PointNormal& pn : out) {
        ASSERT_TRUE(pn.valid);
        EXPECT_GT(pn.normal.dot(n), std::cos(3.0 * M_PI / 180.0)) << "neighbors " << neighbors;
        EXPECT_NEAR(pn.normal.norm(), 1.0, 1e-9);
        EXPECT_LT(pn.curvature, 0.01);
      }
    }
  }
}

TEST(NormalEstimation, SphereNormalsAreRadialAndCurved) {
  // The front half of a 5 cm sphere at 0.8 m, seen from the origin.
  const Eigen::Vector3d c(0.0, 0.0, 0.8);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 120; ++j) {
      const double theta = M_PI / 2 + M_PI / 2 * i / 59.0, phi = 2 * M_PI * j / 120.0;
      const Eigen::Vector3d d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
      points.push_back((c + 0.05 * d).cast<float>());
    }
  const std::vector<int> query = {30 * 120 + 7, 45 * 120 + 60, 59 * 120};
  const std::vector<PointNormal> out = estimateNormals(points, query, 0.015, 0);
  for (std::size_t k = 0; k < query.size(); ++k) {
    ASSERT_TRUE(out[k].valid);
    const Eigen::Vector3d radial = (points[query[k]].cast<double>() - c).normalized();
    EXPECT_GT(out[k].normal.dot(radial), std::cos(3.0 * M_PI / 180.0));
    EXPECT_GT(out[k].curvature, 1e-4);  // curved, unlike the plane
  }
}

TEST(NormalEstimation, IsolatedPointsHaveNoNormal) {
  std::vector<Eigen::Vector3f> points = {{0.0f, 0.0f, 1.0f}, {0.001f, 0.0f, 1.0f},
                                         {0.5f, 0.5f, 1.0f}, {0.5f, 0.501f, 1.0f},
                                         {0.5f, 0.5f, 1.001f}};
  const std::vector<PointNormal> out = estimateNormals(points, {0, 2}, 0.01, 0);
  EXPECT_FALSE(out[0].valid);  // two points within the radius
  EXPECT_TRUE(out[1].valid);   // three
  EXPECT_TRUE(estimateNormals({}, {}, 0.01, 0).empty());
}

TEST(NormalEstimation, FarApartPointsStayBounded) {
  // A stray point kilometres away must not blow up the grid.
  std::mt19937 rng(4);
  std::vector<Eigen::Vector3f> points = planePatch(Eigen::Vector3d::UnitZ(), rng);
  points.push_back({1e7f, -1e7f, 1e7f});
  const std::vector<PointNormal> out = estimateNormals(points, {1300}, 0.015, 0);
  ASSERT_TRUE(out[0].valid);
  EXPECT_GT(std::abs(out[0].normal.z()), std::cos(3.0 * M_PI / 180.0));
}

}  // namespace
}  // namespace cairn::perception::detail
