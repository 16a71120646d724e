// One default gravity: every scene struct starts with the gravity that agrees with its default
// table (core/table.h defaultGravity), and perceived scenes take theirs from the fitted table.
#include <gtest/gtest.h>

#include "cairn/core/scene.h"
#include "cairn/core/table.h"
#include "cairn/perception/point_cloud_scene.h"
#include "cairn/perception/probabilistic_scene.h"
#include "cairn/planner/planning_scene.h"

namespace cairn {
namespace {

TEST(GravityDefault, EveryStructAgreesWithItsDefaultTable) {
  const Eigen::Vector3d g = gravityFromTable(Table{});
  EXPECT_EQ(g, Eigen::Vector3d(0.0, 0.0, -kStandardGravity));
  EXPECT_EQ(defaultGravity(), g);
  const Scene scene;
  const perception::PointCloudScene cloud;
  const perception::ProbabilisticScene probabilistic;
  const planner::PlanningScene planning;
  EXPECT_EQ(scene.gravity, g);
  EXPECT_EQ(cloud.gravity, g);
  EXPECT_EQ(probabilistic.gravity, g);
  EXPECT_EQ(planning.gravity, g);
}

TEST(GravityDefault, FromTableHasStandardMagnitudeAgainstTheNormal) {
  Table t;
  t.normal = Eigen::Vector3d(0.0, -0.6, -0.8);  // a camera looking down at the table: y down
  const Eigen::Vector3d g = gravityFromTable(t);
  EXPECT_NEAR(g.norm(), kStandardGravity, 1e-12);
  EXPECT_NEAR(g.dot(t.normal), -kStandardGravity, 1e-12);
}

}  // namespace
}  // namespace cairn
