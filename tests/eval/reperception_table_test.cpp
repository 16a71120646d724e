// Re-perception keeps the previous table when the new cloud's table points still lie on it
// (cairn/pipeline/reperception.h, sceneFromCloudKeepingTable), and fits it again otherwise.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "cairn/core/error.h"
#include "cairn/eval/step_execution.h"
#include "cairn/pipeline/pipeline.h"
#include "cairn/pipeline/reperception.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/physics.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_builder.h"

namespace cairn::pipeline {
namespace {

struct Clouds {
  PointCloud before, after;
  perception::PointCloudScene before_scene;  // sceneFromCloud of `before`, default options
};

// Two boxes side by side; the right one comes off; both clouds rendered with their own noise.
// Made once for the tests of this file.
const Clouds& renderedRemoval() {
  static const Clouds c = [] {
    synthetic::SceneBuilder b;
    b.addBoxOnTable({0.10, 0.10, 0.10}, -0.10, 0.0);
    const int right = b.addBoxOnTable({0.08, 0.08, 0.06}, 0.10, 0.0);
    const Scene world = synthetic::settle(b.scene(), synthetic::PhysicsOptions{});
    const Scene after = eval::executeStep(world, {{}, right, {}, {}}, {}).after;
    const Eigen::Isometry3d X_WC =
        synthetic::lookAt(Eigen::Vector3d(0.0, -0.6, 0.6), Eigen::Vector3d(0.0, 0.0, 0.05));
    Rng r0(1), r1(2);
    Clouds x;
    x.before = synthetic::renderScene(world, X_WC, {}, {}, r0);
    x.after = synthetic::renderScene(after, X_WC, {}, {}, r1);
    x.before_scene = sceneFromCloud(x.before, "before", PipelineOptions{});
    return x;
  }();
  return c;
}

bool sameTable(const Table& a, const Table& b) {
  return a.normal == b.normal && a.offset == b.offset && a.hull == b.hull;
}

TEST(ReperceptionTableTest, KeepsThePreviousTableWhereItsPointsStillLieOnIt) {
  const Clouds c = renderedRemoval();
  const PipelineOptions options;
  const perception::PointCloudScene& before = c.before_scene;
  bool kept = false;
  const perception::PointCloudScene after =
      sceneFromCloudKeepingTable(c.after, "after", before.table, options, {}, &kept);
  EXPECT_TRUE(kept);
  EXPECT_TRUE(sameTable(after.table, before.table));
  // The rest of the scene is the one sceneFromCloud makes; its own fitted table is the kept
  // one within the tolerance (a new noise draw).
  const perception::PointCloudScene fresh = sceneFromCloud(c.after, "after", options);
  ASSERT_EQ(after.objects.size(), fresh.objects.size());
  for (std::size_t i = 0; i < fresh.objects.size(); ++i) {
    EXPECT_EQ(after.objects[i].id, fresh.objects[i].id);
    EXPECT_EQ(after.objects[i].pixel, fresh.objects[i].pixel);
  }
  EXPECT_EQ(after.table_points.size(), fresh.table_points.size());
  EXPECT_LT(std::acos(std::min(1.0, fresh.table.normal.dot(before.table.normal))), 0.005);
  EXPECT_LT(std::abs(fresh.table.offset - before.table.offset), 0.002);
  EXPECT_TRUE(after.gravity.isApprox(gravityFromTable(before.table)));
}

TEST(ReperceptionTableTest, FitsTheTableAgainWhenThePreviousOneNoLongerFits) {
  const Clouds c = renderedRemoval();
  const PipelineOptions options;
  const perception::PointCloudScene& before = c.before_scene;
  const perception::PointCloudScene fresh = sceneFromCloud(c.after, "after", options);
  // The previous table 5 mm higher (within the 1 cm inlier band, beyond the 2 mm tolerance),
  // tilted by 1 degree about the camera's x axis, and with a hull shrunk to half its size.
  Table higher = before.table;
  higher.offset -= 0.005;
  for (Eigen::Vector3d& v : higher.hull) v += 0.005 * higher.normal;
  Table tilted = before.table;
  tilted.normal = Eigen::AngleAxisd(EIGEN_PI / 180.0, Eigen::Vector3d::UnitX()) * tilted.normal;
  Table smaller = before.table;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : smaller.hull) centre += v;
  centre /= static_cast<double>(smaller.hull.size());
  for (Eigen::Vector3d& v : smaller.hull) v = centre + 0.5 * (v - centre);
  for (const Table* t : {&higher, &tilted, &smaller}) {
    bool kept = true;
    const perception::PointCloudScene after =
        sceneFromCloudKeepingTable(c.after, "after", *t, options, {}, &kept);
    EXPECT_FALSE(kept);
    EXPECT_TRUE(sameTable(after.table, fresh.table));
  }
}

TEST(ReperceptionTableTest, OtherLabelSchemesAndBadOptions) {
  const Clouds c = renderedRemoval();
  PipelineOptions options;
  const perception::PointCloudScene& before = c.before_scene;
  // The segmenter fits the table to find its points: never kept.
  PipelineOptions none = options;
  none.load.labels = perception::LabelScheme::kNone;
  bool kept = true;
  sceneFromCloudKeepingTable(c.after, "after", before.table, none, {}, &kept);
  EXPECT_FALSE(kept);
  ReperceptionOptions bad;
  bad.min_table_inliers = 0.0;
  EXPECT_THROW(sceneFromCloudKeepingTable(c.after, "after", before.table, options, bad),
               InputError);
  bad = {};
  bad.table_tolerance = -1.0;
  EXPECT_THROW(sceneFromCloudKeepingTable(c.after, "after", before.table, options, bad),
               InputError);
  // The loader's given table needs mOSD labels and a usable table.
  perception::SceneLoadOptions load;
  load.labels = perception::LabelScheme::kPlain;
  load.given_table = before.table;
  std::string why;
  EXPECT_FALSE(load.isValid(&why));
  EXPECT_NE(why.find("given_table"), std::string::npos) << why;
  load.labels = perception::LabelScheme::kMosd;
  load.given_table->normal = Eigen::Vector3d(0.0, 0.0, 2.0);
  EXPECT_FALSE(load.isValid(&why));
}

}  // namespace
}  // namespace cairn::pipeline
