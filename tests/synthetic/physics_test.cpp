// Support ground truth by removal on hand-built scenes: each configuration (side by side, stack,
// bridge, leaning, top-down) gives the relations the definition says, and settling is
// deterministic and detects scenes that do not come to rest.
#include "cairn/synthetic/physics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "cairn/core/error.h"
#include "cairn/synthetic/scene_builder.h"

namespace cairn::synthetic {
namespace {

using Edges = std::vector<std::pair<int, int>>;
constexpr int T = kTableId;

/// Settles the scene (it must come to rest) and computes the ground truth.
RemovalSupportTruth truthOf(const Scene& scene, Scene* settled_out = nullptr) {
  PhysicsOptions options;
  SettleSummary summary;
  const Scene settled = settle(scene, options, &summary);
  EXPECT_TRUE(summary.at_rest) << "speed " << summary.max_speed;
  if (settled_out != nullptr) *settled_out = settled;
  RemovalSupportTruth truth = supportByRemoval(settled, options);
  EXPECT_LT(truth.baseline.displacement, 0.2 * options.move_threshold);
  EXPECT_LT(truth.baseline.rotation, 0.2 * options.turn_threshold);
  return truth;
}

std::string describe(const Edges& edges) {
  std::string s;
  for (const auto& [a, b] : edges) s += "(" + std::to_string(a) + "," + std::to_string(b) + ") ";
  return s;
}

TEST(PhysicsTest, SideBySideBoxesOnlyRestOnTheTable) {
  SceneBuilder builder;
  const int a = builder.addBoxOnTable(Eigen::Vector3d(0.1, 0.1, 0.15), 0.0, 0.0);
  const int b = builder.addBoxOnTable(Eigen::Vector3d(0.08, 0.12, 0.1), 0.09, 0.0);  // touching
  const int c = builder.addSphereOnTable(0.04, -0.2, 0.1);
  const RemovalSupportTruth truth = truthOf(builder.scene());
  EXPECT_EQ(truth.direct, (Edges{{T, a}, {T, b}, {T, c}})) << describe(truth.direct);
  EXPECT_TRUE(truth.lost_state.empty()) << describe(truth.lost_state);
  EXPECT_EQ(truth.transitive, truth.direct);
  // The two boxes touch each other: contact alone is not support.
  EXPECT_TRUE(std::count(truth.touching.begin(), truth.touching.end(), std::make_pair(a, b)));
}

TEST(PhysicsTest, StackSupportsDirectlyAndTransitively) {
  SceneBuilder builder;
  const int a = builder.addBoxOnTable(Eigen::Vector3d(0.2, 0.15, 0.1), 0.0, 0.0, 0.2);
  const int b = builder.addBoxOn(a, Eigen::Vector3d(0.12, 0.1, 0.08), 0.01, 0.0, -0.3);
  const int c = builder.addUprightCylinderOn(b, 0.03, 0.1, 0.0, 0.01);
  const RemovalSupportTruth truth = truthOf(builder.scene());
  EXPECT_EQ(truth.direct, (Edges{{T, a}, {a, b}, {b, c}})) << describe(truth.direct);
  EXPECT_EQ(truth.transitive, (Edges{{T, a}, {T, b}, {T, c}, {a, b}, {a, c}, {b, c}}))
      << describe(truth.transitive);
  // Removing the bottom box moves everything above it; removing the top moves nothing.
  EXPECT_TRUE(std::count(truth.lost_state.begin(), truth.lost_state.end(), std::make_pair(a, c)));
  EXPECT_FALSE(std::count(truth.lost_state.begin(), truth.lost_state.end(), std::make_pair(c, b)));
  EXPECT_TRUE(truth.directlySupports(b, c));
  EXPECT_FALSE(truth.directlySupports(a, c));
  EXPECT_TRUE(truth.transitivelySupports(a, c));
}

TEST(PhysicsTest, BridgeRestsOnBothPillars) {
  SceneBuilder builder;
  const int left = builder.addBoxOnTable(Eigen::Vector3d(0.06, 0.1, 0.12), -0.12, 0.0);
  const int right = builder.addUprightCylinderOnTable(0.04, 0.12, 0.12, 0.0);
  Eigen::Isometry3d X = poseXYZYaw(Eigen::Vector3d(0.0, 0.0, 0.12 + 0.01), 0.0);
  const int plank = builder.addBox(Eigen::Vector3d(0.32, 0.08, 0.02), X);
  const RemovalSupportTruth truth = truthOf(builder.scene());
  EXPECT_EQ(truth.direct, (Edges{{T, left}, {T, right}, {left, plank}, {right, plank}}))
      << describe(truth.direct);
}

TEST(PhysicsTest, LeaningPlankIsSupportedByTableAndWall) {
  SceneBuilder builder;
  const int wall = builder.addBoxOnTable(Eigen::Vector3d(0.1, 0.3, 0.3), 0.0, 0.0);
  // A plank (thickness t, length L) leaning at alpha from the vertical against the wall's +x face
  // (x = 0.05), its lower outer edge on the table, its upper inner edge 1 mm from the wall.
  const double t = 0.02, L = 0.25, alpha = 20.0 * M_PI / 180.0;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(-alpha, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const double cz = 0.5 * t * std::sin(alpha) + 0.5 * L * std::cos(alpha);
  const double cx = 0.05 + 0.001 + 0.5 * t * std::cos(alpha) + 0.5 * L * std::sin(alpha);
  X.translation() = Eigen::Vector3d(cx, 0.0, cz);
  const int plank = builder.addBox(Eigen::Vector3d(t, 0.1, L), X);
  Scene settled;
  const RemovalSupportTruth truth = truthOf(builder.scene(), &settled);
  EXPECT_EQ(truth.direct, (Edges{{T, wall}, {T, plank}, {wall, plank}})) << describe(truth.direct);
  // It still leans: its axis is tilted by about alpha.
  const Eigen::Vector3d axis = settled.objects[1].primitive.box()->R_CB * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::acos(axis.z()), alpha, 0.05);
}

/// A plank leaning at alpha from the vertical against a heavy block, settled with `friction`.
/// Returns its final angle from the vertical, rad.
double leaningAngleAfterSettling(double alpha, double friction) {
  SceneBuilder builder;
  builder.addBoxOnTable(Eigen::Vector3d(0.1, 0.3, 0.3), 0.0, 0.0);
  const double t = 0.02, L = 0.25;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(-alpha, Eigen::Vector3d::UnitY()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.051 + 0.5 * t * std::cos(alpha) + 0.5 * L * std::sin(alpha),
                                    0.0, 0.5 * t * std::sin(alpha) + 0.5 * L * std::cos(alpha));
  builder.addBox(Eigen::Vector3d(t, 0.1, L), X);
  PhysicsOptions options;
  options.friction = friction;
  bool at_rest = false;
  const Scene settled = settle(builder.scene(), options, &at_rest);
  EXPECT_TRUE(at_rest);
  const Eigen::Vector3d axis = settled.objects[1].primitive.box()->R_CB * Eigen::Vector3d::UnitZ();
  return std::acos(std::min(1.0, std::abs(axis.z())));
}

TEST(PhysicsTest, LeaningLimitFollowsCoulombFriction) {
  // A ladder with friction mu at both ends stays up while tan(alpha) <= 2 mu / (1 - mu^2):
  // 53.1 deg for mu = 0.5, 22.6 deg for mu = 0.2 (a thin plank; its thickness shifts it a little).
  const double deg = M_PI / 180.0;
  EXPECT_NEAR(leaningAngleAfterSettling(48 * deg, 0.5), 48 * deg, 2 * deg);
  EXPECT_NEAR(leaningAngleAfterSettling(60 * deg, 0.5), 90 * deg, 2 * deg);  // slid down flat
  EXPECT_NEAR(leaningAngleAfterSettling(18 * deg, 0.2), 18 * deg, 2 * deg);
  EXPECT_NEAR(leaningAngleAfterSettling(28 * deg, 0.2), 90 * deg, 2 * deg);
}

TEST(PhysicsTest, TopDownCounterweightHoldsTheOverhang) {
  SceneBuilder builder;
  const int pillar = builder.addBoxOnTable(Eigen::Vector3d(0.1, 0.1, 0.1), 0.0, 0.0);
  // A plank overhanging to +x (its centre of mass beyond the pillar's edge at x = 0.05) ...
  const int plank = builder.addBox(Eigen::Vector3d(0.4, 0.1, 0.02),
                                   poseXYZYaw(Eigen::Vector3d(0.12, 0.0, 0.11), 0.0));
  // ... held down by a block on its other end.
  const int weight = builder.addBox(Eigen::Vector3d(0.06, 0.1, 0.15),
                                    poseXYZYaw(Eigen::Vector3d(-0.04, 0.0, 0.12 + 0.075), 0.0));
  const RemovalSupportTruth truth = truthOf(builder.scene());
  EXPECT_EQ(truth.direct, (Edges{{T, pillar}, {pillar, plank}, {plank, weight}, {weight, plank}}))
      << describe(truth.direct);
  // Removing the pillar drops both; the weight does not touch the pillar.
  EXPECT_TRUE(
      std::count(truth.lost_state.begin(), truth.lost_state.end(), std::make_pair(pillar, weight)));
  EXPECT_FALSE(truth.directlySupports(pillar, weight));
  EXPECT_TRUE(truth.transitivelySupports(pillar, weight));
}

TEST(PhysicsTest, UnstableSceneIsNotAtRest) {
  SceneBuilder builder(0.6, 0.6);
  const int bottom = builder.addSphereOnTable(0.05, 0.0, 0.0);
  // A sphere balanced slightly off the top of another: it rolls off and away, off the table.
  builder.addSphere(0.05, Eigen::Vector3d(0.002, 0.0, 0.2));
  SettleSummary summary;
  PhysicsOptions options;
  const Scene settled = settle(builder.scene(), options, &summary);
  EXPECT_FALSE(summary.at_rest);
  EXPECT_GT(summary.max_displacement, 0.1);
  EXPECT_EQ(settled.objects.size(), 2u);
  EXPECT_EQ(settled.objects[0].id, bottom);
}

TEST(PhysicsTest, TiltedBoxFallsFlatAndComesToRest) {
  SceneBuilder builder;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0, 0, 0.1);
  builder.addBox(Eigen::Vector3d(0.1, 0.1, 0.1), X);
  bool at_rest = false;
  const Scene settled = settle(builder.scene(), PhysicsOptions{}, &at_rest);
  EXPECT_TRUE(at_rest);
  // Resting on a face: the centre is half an edge above the table.
  EXPECT_NEAR(settled.objects[0].primitive.center().z(), 0.05, 0.003);
}

TEST(PhysicsTest, DeterministicResults) {
  SceneBuilder builder;
  const int a = builder.addBoxOnTable(Eigen::Vector3d(0.2, 0.15, 0.1), 0.0, 0.0, 0.2);
  builder.addBoxOn(a, Eigen::Vector3d(0.12, 0.1, 0.08), 0.05, 0.0, -0.3);
  builder.addSphere(0.03, Eigen::Vector3d(0.2, 0.1, 0.1));  // dropped
  PhysicsOptions options;
  const Scene s1 = settle(builder.scene(), options, static_cast<bool*>(nullptr));
  const Scene s2 = settle(builder.scene(), options, static_cast<bool*>(nullptr));
  for (std::size_t i = 0; i < s1.objects.size(); ++i) {
    EXPECT_EQ(s1.objects[i].primitive.state(), s2.objects[i].primitive.state());
  }
  const RemovalSupportTruth t1 = supportByRemoval(s1, options);
  const RemovalSupportTruth t2 = supportByRemoval(s2, options);
  EXPECT_EQ(t1.direct, t2.direct);
  EXPECT_EQ(t1.lost_state, t2.lost_state);
  EXPECT_EQ(t1.baseline.displacement, t2.baseline.displacement);
}

TEST(PhysicsTest, RejectsBadInput) {
  PhysicsOptions options;
  std::string why;
  EXPECT_TRUE(options.isValid(&why)) << why;
  options.time_step = 0.0;
  EXPECT_FALSE(options.isValid(&why));
  EXPECT_NE(why.find("time_step"), std::string::npos);
  SceneBuilder builder;
  builder.addSphereOnTable(0.05, 0, 0);
  EXPECT_THROW(settle(builder.scene(), options, static_cast<bool*>(nullptr)), InputError);
  Scene duplicate = builder.scene();
  duplicate.objects.push_back(duplicate.objects[0]);
  EXPECT_THROW(supportByRemoval(duplicate, PhysicsOptions{}), InputError);
  options = PhysicsOptions{};
  options.rest_time = 10.0;  // longer than settle_time
  EXPECT_FALSE(options.isValid(&why));
}

}  // namespace
}  // namespace cairn::synthetic
