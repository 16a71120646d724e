// Tests of the segmentation of unlabelled clouds (LCCP and Euclidean) on rendered Kinect-like
// scenes, of the segment/ground-truth matching, and of loadScene with --labels none.
#include "cairn/perception/segmentation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <set>

#include "cairn/core/error.h"
#include "cairn/eval/segmentation_matching.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_builder.h"

namespace cairn::perception {
namespace {

using synthetic::SceneBuilder;

// Renders a world scene with Kinect noise from about 1 m, looking down at 45 degrees.
PointCloud render(const SceneBuilder& builder, std::uint64_t seed = 1) {
  const Eigen::Isometry3d X_WC =
      synthetic::lookAt(Eigen::Vector3d(-0.7, 0.1, 0.75), Eigen::Vector3d(0.0, 0.0, 0.05));
  synthetic::RenderOptions options;
  options.seed = seed;
  return synthetic::renderScene(builder.scene(), X_WC, synthetic::CameraIntrinsics{}, options);
}

// The rendered ground truth (mOSD labels) as objects.
std::vector<ObjectPoints> groundTruth(const PointCloud& cloud) {
  SceneLoadOptions o;
  o.min_object_points = 0;
  return makeScene(cloud, "gt", o).objects;
}

void expectInputError(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no InputError, expected one containing '" << needle << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// Each ground-truth object is matched by exactly one segment that covers it well.
void expectOneSegmentPerObject(const PointCloudScene& segmented,
                               const std::vector<ObjectPoints>& gt) {
  const eval::SegmentOverlap overlap = eval::computeSegmentOverlap(segmented.objects, gt);
  const eval::SceneSegmentationScore score = eval::scoreSegmentation(overlap);
  EXPECT_EQ(segmented.objects.size(), gt.size());
  EXPECT_EQ(score.spurious_segments, 0);
  EXPECT_EQ(score.under_segmented, 0);
  ASSERT_EQ(score.objects.size(), gt.size());
  for (const eval::ObjectSegmentationScore& o : score.objects) {
    EXPECT_EQ(o.segments, 1) << "object " << o.object_id;
    EXPECT_FALSE(o.overSegmented()) << "object " << o.object_id;
    EXPECT_GT(o.precision(), 0.9) << "object " << o.object_id;
    EXPECT_GT(o.recall(), 0.8) << "object " << o.object_id;
  }
}

TEST(Segmentation, MethodNamesAndOptions) {
  for (SegmentationMethod m : {SegmentationMethod::kLccp, SegmentationMethod::kEuclidean}) {
    EXPECT_EQ(segmentationMethodFromString(toString(m)), m);
  }
  EXPECT_THROW(segmentationMethodFromString("region-growing"), InputError);
  SegmentationOptions o;
  std::string why;
  EXPECT_TRUE(o.isValid(&why)) << why;
  o.seed_resolution = o.voxel_resolution;
  EXPECT_FALSE(o.isValid(&why));
  o = {};
  o.max_height = o.min_height;
  EXPECT_FALSE(o.isValid(&why));
  o = {};
  o.concavity_tolerance_deg = 90;
  EXPECT_FALSE(o.isValid(&why));
  o = {};
  o.cluster_tolerance = 0;
  EXPECT_FALSE(o.isValid(&why));
  o = {};
  o.min_segment_points = 0;
  EXPECT_FALSE(o.isValid(&why));
  expectInputError([&] { segmentScene(PointCloud{}, "opts", o); }, "opts: segmentation options");
}

TEST(Segmentation, SeparatedObjectsGiveOneSegmentEach) {
  SceneBuilder builder(1.2, 0.8);
  builder.addBoxOnTable(Eigen::Vector3d(0.12, 0.08, 0.10), -0.05, -0.2, 0.3);
  builder.addUprightCylinderOnTable(0.04, 0.15, 0.1, 0.05);
  builder.addSphereOnTable(0.05, -0.15, 0.18);
  builder.addLyingCylinderOnTable(0.035, 0.16, 0.25, -0.2, 0.5);
  const PointCloud cloud = render(builder);
  const std::vector<ObjectPoints> gt = groundTruth(cloud);
  ASSERT_EQ(gt.size(), 4u);
  for (SegmentationMethod m : {SegmentationMethod::kLccp, SegmentationMethod::kEuclidean}) {
    SCOPED_TRACE(toString(m));
    SegmentationOptions o;
    o.method = m;
    SegmentationReport report;
    const PointCloudScene s = segmentScene(cloud, "separated", o, &report);
    EXPECT_EQ(s.source, "separated");
    expectOneSegmentPerObject(s, gt);
    // Ids 2, 3, ... and pixel indices into the organized cloud.
    for (std::size_t k = 0; k < s.objects.size(); ++k) {
      EXPECT_EQ(s.objects[k].id, static_cast<int>(k) + 2);
      for (std::size_t j = 0; j < s.objects[k].points.size(); j += 97) {
        EXPECT_EQ(s.cloud.points[s.objects[k].pixel[j]], s.objects[k].points[j]);
      }
    }
    // The table: the world's z = 0 plane seen from above (normal towards the camera, -y-ish).
    EXPECT_LT(s.table.normal.y(), -0.5);
    EXPECT_GT(report.table_inliers, 50000u);
    EXPECT_NEAR((s.gravity + 9.81 * s.table.normal).norm(), 0.0, 1e-9);
    if (m == SegmentationMethod::kLccp) {
      EXPECT_GT(report.supervoxels, 4u);
    }
  }
}

TEST(Segmentation, LccpSplitsTouchingBoxes) {
  // A low box in front of a tall one, touching it: the tall box's front face above the low box
  // meets the low box's top at a concave edge. (Their widths differ so that no two visible
  // faces are coplanar: LCCP merges coplanar touching faces, as any convexity criterion must.)
  SceneBuilder builder(1.2, 0.8);
  builder.addBoxOnTable(Eigen::Vector3d(0.12, 0.14, 0.08), -0.06, 0.0);
  builder.addBoxOnTable(Eigen::Vector3d(0.12, 0.10, 0.18), 0.06, 0.0);
  const PointCloud cloud = render(builder, 3);
  const std::vector<ObjectPoints> gt = groundTruth(cloud);
  ASSERT_EQ(gt.size(), 2u);

  SegmentationOptions lccp;
  expectOneSegmentPerObject(segmentScene(cloud, "touching", lccp), gt);

  // Euclidean clustering cannot separate them: one segment holding both.
  SegmentationOptions euclidean;
  euclidean.method = SegmentationMethod::kEuclidean;
  const PointCloudScene merged = segmentScene(cloud, "touching", euclidean);
  EXPECT_EQ(merged.objects.size(), 1u);
  EXPECT_EQ(
      eval::scoreSegmentation(eval::computeSegmentOverlap(merged.objects, gt)).under_segmented, 1);
}

TEST(Segmentation, NoTableOrNothingAboveIsAnError) {
  // A few scattered points: no plane of min_inliers points.
  PointCloud scatter;
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  for (int i = 0; i < 30; ++i) scatter.points.emplace_back(u(rng), u(rng), 1.0f + u(rng));
  scatter.width = 30;
  expectInputError([&] { segmentScene(scatter, "scatter", {}); }, "scatter: no table");

  // An empty table.
  SceneBuilder empty(1.2, 0.8);
  expectInputError([&] { segmentScene(render(empty), "empty", {}); },
                   "empty: no object above the table");

  // Only a 4 mm-high object: nothing above the minimum height of 1 cm but a few noisy points.
  SceneBuilder flat(1.2, 0.8);
  flat.addBoxOnTable(Eigen::Vector3d(0.1, 0.1, 0.004), 0.0, 0.0);
  expectInputError([&] { segmentScene(render(flat), "flat", {}); }, "no object above the table");

  // All NaN.
  PointCloud nan_cloud;
  nan_cloud.points.assign(10, Eigen::Vector3f::Constant(std::nanf("")));
  nan_cloud.width = 10;
  expectInputError([&] { segmentScene(nan_cloud, "nan", {}); }, "no finite point");
  // Inconsistent sizes.
  PointCloud bad = scatter;
  bad.width = 29;
  expectInputError([&] { segmentScene(bad, "bad", {}); }, "width*height");
}

TEST(Segmentation, LoadSceneWithLabelsNone) {
  SceneBuilder builder(1.2, 0.8);
  builder.addBoxOnTable(Eigen::Vector3d(0.1, 0.1, 0.1), 0.0, -0.15);
  builder.addSphereOnTable(0.05, 0.0, 0.15);
  const PointCloud cloud = render(builder, 5);
  SceneLoadOptions o;
  o.labels = LabelScheme::kNone;
  o.gravity = Eigen::Vector3d(0, 9.8, 0);
  const PointCloudScene s = makeScene(cloud, "none", o);
  EXPECT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.gravity, Eigen::Vector3d(0, 9.8, 0));
  expectOneSegmentPerObject(s, groundTruth(cloud));
}

// ---- Matching ------------------------------------------------------------------------------

ObjectPoints object(int id, std::vector<std::int64_t> pixels) {
  ObjectPoints o;
  o.id = id;
  for (std::int64_t p : pixels) {
    o.points.emplace_back(static_cast<float>(p), 0.f, 1.f);
    o.pixel.push_back(p);
  }
  return o;
}

TEST(SegmentationMatching, PixelOverlapsAndScores) {
  // GT: object 2 = pixels 0..9, object 3 = 10..19, object 4 = 20..29 (missed).
  std::vector<ObjectPoints> gt = {object(2, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}),
                                  object(3, {10, 11, 12, 13, 14, 15, 16, 17, 18, 19}),
                                  object(4, {20, 21, 22, 23, 24, 25, 26, 27, 28, 29})};
  // Segment 2 = half of object 2; segment 3 = the other half of 2 plus all of 3 (and 2 table
  // pixels); segment 4 = table only.
  std::vector<ObjectPoints> seg = {
      object(2, {0, 1, 2, 3, 4}),
      object(3, {5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 100, 101}),
      object(4, {200, 201})};
  const eval::SegmentOverlap overlap = eval::computeSegmentOverlap(seg, gt);
  EXPECT_EQ(overlap.shared.at({2, 2}), 5u);
  EXPECT_EQ(overlap.shared.at({3, 2}), 5u);
  EXPECT_EQ(overlap.shared.at({3, 3}), 10u);
  EXPECT_EQ(overlap.shared.count({4, 2}), 0u);
  const std::map<int, int> match = eval::matchSegmentsToGroundTruth(overlap);
  EXPECT_EQ(match, (std::map<int, int>{{2, 2}, {3, 3}}));
  const eval::SceneSegmentationScore score = eval::scoreSegmentation(overlap);
  EXPECT_EQ(score.segments, 3);
  EXPECT_EQ(score.spurious_segments, 1);
  EXPECT_EQ(score.under_segmented, 1);  // segment 3 holds half of 2 and all of 3
  ASSERT_EQ(score.objects.size(), 3u);
  EXPECT_TRUE(score.objects[0].overSegmented());  // 2 split over segments 2 and 3
  EXPECT_DOUBLE_EQ(score.objects[0].precision(), 1.0);
  EXPECT_DOUBLE_EQ(score.objects[0].recall(), 0.5);
  EXPECT_DOUBLE_EQ(score.objects[1].precision(), 10.0 / 17.0);
  EXPECT_DOUBLE_EQ(score.objects[1].recall(), 1.0);
  EXPECT_TRUE(score.objects[2].missed());
  EXPECT_DOUBLE_EQ(score.objects[2].recall(), 0.0);
}

TEST(SegmentationMatching, NearestPointsForUnorganizedClouds) {
  std::vector<ObjectPoints> gt = {object(5, {0, 1, 2, 3}), object(6, {10, 11})};
  for (auto& o : gt) std::fill(o.pixel.begin(), o.pixel.end(), -1);
  ObjectPoints seg;
  seg.id = 2;
  seg.points = {{0.0005f, 0, 1}, {1, 0, 1}, {10, 0.001f, 1}, {50, 0, 1}};
  seg.pixel.assign(4, -1);
  const eval::SegmentOverlap overlap = eval::computeSegmentOverlap({seg}, gt, 0.002);
  EXPECT_EQ(overlap.shared.at({2, 5}), 2u);
  EXPECT_EQ(overlap.shared.at({2, 6}), 1u);
  EXPECT_EQ(eval::matchSegmentsToGroundTruth({seg}, gt), (std::map<int, int>{{2, 5}}));
}

}  // namespace
}  // namespace cairn::perception
