// Tests of the table fit: plane accuracy, orientation, hull, determinism and errors.
#include "cairn/perception/table_fitter.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "cairn/core/error.h"

namespace cairn::perception {
namespace {

// A table 1 m below-in-front of the camera: plane through (0, 0.4, 1.2) with upward normal
// tilted from -y (camera frame: y down), as a Kinect sees it.
struct Synthetic {
  Eigen::Vector3d normal;  // upward
  Eigen::Vector3d origin;  // a point on the plane
  Eigen::Vector3d u, v;    // in-plane axes
  std::vector<Eigen::Vector3f> table;
  std::vector<Eigen::Vector3f> objects;
};

Synthetic makeTable(int n_table, double noise, int n_outliers, std::uint32_t seed) {
  Synthetic s;
  s.normal = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitX()) * Eigen::Vector3d(0, -1, 0);
  s.origin = Eigen::Vector3d(0, 0.4, 1.2);
  s.u = Eigen::Vector3d::UnitX();
  s.v = s.normal.cross(s.u).normalized();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> side(-0.4, 0.4);
  std::normal_distribution<double> g(0.0, noise);
  for (int i = 0; i < n_table; ++i) {
    const Eigen::Vector3d p = s.origin + side(rng) * s.u + side(rng) * s.v + g(rng) * s.normal;
    s.table.push_back(p.cast<float>());
  }
  std::uniform_real_distribution<double> cube(-1.0, 1.0);
  // Clutter off the plane (>= 3 cm away), e.g. the floor and walls seen around the table.
  while (n_outliers > 0) {
    const Eigen::Vector3d d(cube(rng), cube(rng), cube(rng));
    if (std::abs(d.dot(s.normal)) < 0.03) continue;
    s.table.push_back((s.origin + d).cast<float>());
    --n_outliers;
  }
  // Objects: a box 5..15 cm above the table.
  std::uniform_real_distribution<double> small(-0.05, 0.05), up(0.05, 0.15);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p = s.origin + small(rng) * s.u + small(rng) * s.v + up(rng) * s.normal;
    s.objects.push_back(p.cast<float>());
  }
  return s;
}

double signedArea(const std::vector<Eigen::Vector3d>& hull, const Eigen::Vector3d& n) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < hull.size(); ++i) sum += hull[i].cross(hull[(i + 1) % hull.size()]);
  return 0.5 * sum.dot(n);
}

TEST(TableFitter, OptionsValidation) {
  TableFitOptions o;
  std::string why;
  EXPECT_TRUE(o.isValid(&why));
  o.distance_threshold = 0;
  EXPECT_FALSE(o.isValid(&why));
  EXPECT_NE(why.find("distance_threshold"), std::string::npos);
  o = {};
  o.distance_threshold = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(o.isValid(nullptr));
  o = {};
  o.max_iterations = 0;
  EXPECT_FALSE(o.isValid(&why));
  o = {};
  o.min_inliers = 2;
  EXPECT_FALSE(o.isValid(&why));
  const Synthetic s = makeTable(500, 0.002, 0, 1);
  EXPECT_THROW(fitTable(s.table, s.objects, o), InputError);
}

TEST(TableFitter, RecoversNoisyPlaneWithOutliers) {
  const Synthetic s = makeTable(5000, 0.003, 1500, 2);
  const TableFit fit = fitTablePlane(s.table, s.objects, TableFitOptions{});
  EXPECT_NEAR(fit.table.normal.norm(), 1.0, 1e-9);
  EXPECT_GT(fit.table.normal.dot(s.normal), std::cos(0.01));  // within 0.6 degrees
  EXPECT_NEAR(fit.table.height(s.origin), 0.0, 0.002);
  EXPECT_TRUE(fit.table.problem().empty()) << fit.table.problem();
  // Nearly all table points are inliers, few outliers are.
  int table_inliers = 0;
  for (int i : fit.inliers) table_inliers += i < 5000;
  EXPECT_GT(table_inliers, 4900);
  EXPECT_LT(static_cast<int>(fit.inliers.size()) - table_inliers, 100);
  // The hull: counter-clockwise around the normal, about 0.8 x 0.8 m, on the plane.
  ASSERT_GE(fit.table.hull.size(), 4u);
  EXPECT_NEAR(signedArea(fit.table.hull, fit.table.normal), 0.64, 0.03);
  for (const auto& h : fit.table.hull) EXPECT_NEAR(fit.table.height(h), 0.0, 1e-9);
  for (int i : fit.inliers) {
    EXPECT_TRUE(fit.table.containsProjection(s.table[i].cast<double>(), 1e-6));
  }
  // Gravity from this table points down (camera +y mostly).
  EXPECT_LT(fit.table.normal.y(), 0);
}

TEST(TableFitter, NormalPointsTowardsObjectsOrCamera) {
  const Synthetic s = makeTable(2000, 0.002, 0, 3);
  // With objects above (camera side): normal = s.normal.
  EXPECT_GT(fitTable(s.table, s.objects, {}).normal.dot(s.normal), 0.99);
  // Objects mirrored below the plane: the normal follows them.
  std::vector<Eigen::Vector3f> below;
  for (const auto& p : s.objects) {
    const Eigen::Vector3d q = p.cast<double>();
    below.push_back((q - 2 * (q - s.origin).dot(s.normal) * s.normal).cast<float>());
  }
  EXPECT_LT(fitTable(s.table, below, {}).normal.dot(s.normal), -0.99);
  // No objects: towards the camera at the origin, which is above this table.
  const Table t = fitTable(s.table, {}, {});
  EXPECT_GT(t.normal.dot(s.normal), 0.99);
  EXPECT_GT(t.height(Eigen::Vector3d::Zero()), 0);
}

TEST(TableFitter, DeterministicPerSeedAndStableAcrossSeeds) {
  const Synthetic s = makeTable(3000, 0.004, 1000, 4);
  TableFitOptions o;
  const TableFit a = fitTablePlane(s.table, s.objects, o);
  const TableFit b = fitTablePlane(s.table, s.objects, o);
  EXPECT_EQ(a.table.normal, b.table.normal);
  EXPECT_EQ(a.table.offset, b.table.offset);
  EXPECT_EQ(a.inliers, b.inliers);
  for (std::uint64_t seed : {1, 2, 99}) {
    o.seed = seed;
    const Table t = fitTable(s.table, s.objects, o);
    EXPECT_GT(t.normal.dot(a.table.normal), std::cos(0.01)) << seed;
    EXPECT_NEAR(t.offset, a.table.offset, 0.003) << seed;
  }
}

TEST(TableFitter, IgnoresNonFinitePoints) {
  Synthetic s = makeTable(1000, 0.001, 0, 5);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  s.table.insert(s.table.begin(), Eigen::Vector3f(nan, 0, 0));
  s.table.push_back(Eigen::Vector3f(0, std::numeric_limits<float>::infinity(), 1));
  const TableFit fit = fitTablePlane(s.table, s.objects, {});
  EXPECT_GT(fit.table.normal.dot(s.normal), 0.99);
  for (int i : fit.inliers) {
    EXPECT_NE(i, 0);
    EXPECT_NE(i, static_cast<int>(s.table.size()) - 1);
  }
  EXPECT_EQ(fit.inliers.front(), 1);  // indices refer to the input, shifted by the NaN point
}

TEST(TableFitter, TooFewPointsIsNoTable) {
  const Synthetic s = makeTable(10, 0.001, 0, 6);
  try {
    fitTable(s.table, s.objects, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no table"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fitTable({}, {}, {}), InputError);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(fitTable(std::vector<Eigen::Vector3f>(1000, Eigen::Vector3f(nan, nan, nan)), {}, {}),
               InputError);
}

TEST(TableFitter, NoDominantPlaneIsNoTable) {
  // Points scattered in a 2 m cube: no plane holds 2000 of them within 5 mm.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Eigen::Vector3f> scatter;
  for (int i = 0; i < 3000; ++i) scatter.emplace_back(u(rng), u(rng), 2 + u(rng));
  TableFitOptions o;
  o.distance_threshold = 0.005;
  o.min_inliers = 2000;
  try {
    fitTable(scatter, {}, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no table: the best plane has"), std::string::npos)
        << e.what();
  }
}

TEST(TableFitter, ProjectedConvexHullOfAGrid) {
  Table t;
  t.normal = Eigen::Vector3d(0, 0, 1);
  t.offset = -0.5;  // z = 0.5
  std::vector<Eigen::Vector3f> grid;
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) grid.emplace_back(0.1f * i, 0.1f * j, 0.5f + 0.01f * (i % 3));
  }
  const auto hull = projectedConvexHull(t, grid);
  ASSERT_EQ(hull.size(), 4u);  // collinear edge points dropped
  EXPECT_NEAR(signedArea(hull, t.normal), 1.0, 1e-5);
  for (const auto& h : hull) EXPECT_NEAR(h.z(), 0.5, 1e-9);
  // Flipping the normal keeps the hull counter-clockwise around it.
  t.normal = -t.normal;
  t.offset = -t.offset;
  EXPECT_NEAR(signedArea(projectedConvexHull(t, grid), t.normal), 1.0, 1e-5);
  // Degenerate inputs.
  EXPECT_TRUE(projectedConvexHull(t, {}).empty());
  EXPECT_EQ(projectedConvexHull(t, {Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(0, 0, 2)}).size(),
            1u);
}

}  // namespace
}  // namespace cairn::perception
