#include "cairn/core/primitive.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cairn/core/error.h"
#include "cairn/core/primitive_extent.h"

namespace cairn {
namespace {

Box unitBox() {
  Box b;
  b.center = {0.1, -0.2, 0.8};
  b.R_CB = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized());
  b.size = {0.2, 0.1, 0.05};
  return b;
}

TEST(PrimitiveTest, StateRoundTripPerType) {
  Cylinder c;
  c.center = {0.0, 0.1, 0.9};
  c.axis = Eigen::Vector3d(0.1, -1.0, 0.2).normalized();
  c.radius = 0.04;
  c.height = 0.2;
  Sphere s;
  s.center = {0.3, 0.0, 1.0};
  s.radius = 0.06;
  for (const Primitive& p : {Primitive(unitBox()), Primitive(c), Primitive(s)}) {
    const Eigen::VectorXd x = p.state();
    ASSERT_EQ(x.size(), stateDimension(p.type()));
    const Primitive q = Primitive::fromState(p.type(), x);
    EXPECT_TRUE(q.state().isApprox(x, 1e-12)) << toString(p.type());
    EXPECT_TRUE(q.problem().empty());
  }
}

TEST(PrimitiveTest, FromStateRejectsBadStates) {
  EXPECT_THROW(Primitive::fromState(PrimitiveType::kSphere, Eigen::VectorXd::Zero(3)), InputError);
  Eigen::VectorXd s(4);
  s << 0, 0, 1, -0.1;
  EXPECT_THROW(Primitive::fromState(PrimitiveType::kSphere, s), InputError);
  s << 0, NAN, 1, 0.1;
  EXPECT_THROW(Primitive::fromState(PrimitiveType::kSphere, s), InputError);
  Eigen::VectorXd box = Primitive(unitBox()).state();
  box.segment<4>(3).setZero();
  EXPECT_THROW(Primitive::fromState(PrimitiveType::kBox, box), InputError);
}

// The signed distance of random points agrees with a brute-force estimate from the surface
// normal: moving p by -d along the normal lands on the surface.
TEST(PrimitiveTest, SignedDistanceIsConsistentWithNormals) {
  Cylinder c;
  c.center = {0.0, 0.0, 1.0};
  c.axis = Eigen::Vector3d(0.3, 0.2, 1.0).normalized();
  c.radius = 0.05;
  c.height = 0.3;
  Sphere s;
  s.radius = 0.1;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (const Primitive& p : {Primitive(unitBox()), Primitive(c), Primitive(s)}) {
    for (int i = 0; i < 500; ++i) {
      const Eigen::Vector3d x = p.center() + Eigen::Vector3d(u(rng), u(rng), u(rng));
      const double d = p.signedDistance(x);
      const Eigen::Vector3d n = p.surfaceNormal(x);
      const Eigen::Vector3d on = x - d * n;
      EXPECT_NEAR(p.signedDistance(on), 0.0, 1e-9) << toString(p.type()) << " at " << i;
    }
  }
}

TEST(PrimitiveTest, BoundsContainTheSurface) {
  Cylinder c;
  c.axis = Eigen::Vector3d(1, 1, 0).normalized();
  c.radius = 0.05;
  c.height = 0.2;
  for (const Primitive& p : {Primitive(unitBox()), Primitive(c)}) {
    const auto bounds = p.bounds();
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d x = p.center() + Eigen::Vector3d(u(rng), u(rng), u(rng));
      if (p.signedDistance(x) < 0) {
        EXPECT_TRUE(bounds.contains(x));
      }
    }
  }
}

TEST(PrimitiveTest, VolumeAndTransform) {
  const Primitive b(unitBox());
  EXPECT_NEAR(b.volume(), 0.2 * 0.1 * 0.05, 1e-15);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.rotate(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitY()));
  X.translation() << 0.5, 0.0, -0.2;
  const Primitive t = b.transformed(X);
  const Eigen::Vector3d p(0.15, -0.18, 0.81);
  EXPECT_NEAR(t.signedDistance(X * p), b.signedDistance(p), 1e-12);
}

// The half-width along a direction is the largest |n . (x - c)| over the primitive's surface:
// checked against dense samples of the surface's extreme candidates (box corners, cylinder rims).
TEST(PrimitiveExtent, HalfWidthIsTheFarthestPointAlongTheDirection) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  Box b;
  b.center = {0.1, 0.2, 0.3};
  b.R_CB = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  b.size = {0.1, 0.04, 0.2};
  double corners = 0.0;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d s((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
    corners = std::max(corners, std::abs(n.dot(b.R_CB * s.cwiseProduct(b.size))));
  }
  EXPECT_NEAR(halfWidthAlong(b, 2.0 * n), corners, 1e-12);  // the direction is normalized
  Cylinder c;
  c.center = {0.0, 0.0, 0.5};
  c.axis = Eigen::Vector3d(1.0, 0.2, 0.4).normalized();
  c.radius = 0.03;
  c.height = 0.12;
  const Eigen::Vector3d u = c.axis.unitOrthogonal(), v = c.axis.cross(u);
  double rims = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double t = 2.0 * M_PI * k / 20000;
    for (double side : {-0.5, 0.5}) {
      const Eigen::Vector3d x = side * c.height * c.axis + c.radius * (std::cos(t) * u + std::sin(t) * v);
      rims = std::max(rims, std::abs(n.dot(x)));
    }
  }
  EXPECT_NEAR(halfWidthAlong(c, n), rims, 1e-6);
  Sphere s;
  s.center = {1.0, 2.0, 3.0};
  s.radius = 0.07;
  EXPECT_DOUBLE_EQ(halfWidthAlong(s, n), 0.07);
  // Above a table: a sphere resting on it touches it, one sunk by 1 cm is 1 cm below.
  Table table;
  table.normal = Eigen::Vector3d(0.0, -1.0, 0.0);
  table.offset = 0.4;  // the plane y = 0.4 (camera frame, y down)
  s.center = {0.0, 0.4 - 0.07, 1.0};
  EXPECT_NEAR(lowestHeightAbove(s, table), 0.0, 1e-12);
  s.center.y() += 0.01;
  EXPECT_NEAR(lowestHeightAbove(s, table), -0.01, 1e-12);
}

}  // namespace
}  // namespace cairn
