// The modified RANSAC on rendered Kinect clouds of known primitives: type probabilities, means,
// partial-view variances, table contact, degenerate input, determinism.
#include "cairn/perception/primitive_fitter.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cairn/core/error.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_builder.h"
#include "state_alignment.h"

namespace cairn::perception {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Rendered {
  PointCloudScene scene;  // as perception sees it
  Scene truth_C;          // the ground truth in the camera frame
};

Rendered render(const synthetic::SceneBuilder& builder, const Eigen::Vector3d& eye_W,
                const Eigen::Vector3d& target_W, std::uint64_t seed = 7) {
  const Eigen::Isometry3d X_WC = synthetic::lookAt(eye_W, target_W);
  synthetic::RenderOptions options;
  Rng rng(seed);
  PointCloud cloud =
      synthetic::renderScene(builder.scene(), X_WC, synthetic::CameraIntrinsics{}, options, rng);
  Rendered r;
  r.scene = makeScene(std::move(cloud), "synthetic", SceneLoadOptions{});
  r.truth_C = synthetic::toCameraFrame(builder.scene(), X_WC);
  return r;
}

const ObjectDistribution& objectWithId(const ProbabilisticScene& s, int id) {
  for (const ObjectDistribution& o : s.objects)
    if (o.id == id) return o;
  throw std::logic_error("no object " + std::to_string(id));
}

double angleBetweenAxes(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

// The lowest point of a primitive above the table, m.
double lowestHeight(const Primitive& p, const Table& t) {
  if (const Box* b = p.box()) {
    double lo = 1e9;
    const Eigen::Matrix3d R = b->R_CB.toRotationMatrix();
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d s((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
      lo = std::min(lo, t.height(b->center + R * s.cwiseProduct(b->size)));
    }
    return lo;
  }
  if (const Cylinder* c = p.cylinder()) {
    const double cosA = std::abs(c->axis.dot(t.normal));
    return t.height(c->center) - 0.5 * c->height * cosA -
           c->radius * std::sqrt(std::max(0.0, 1.0 - cosA * cosA));
  }
  return t.height(p.sphere()->center) - p.sphere()->radius;
}

TEST(PrimitiveFitter, OptionsValidation) {
  FitterOptions o;
  std::string why;
  EXPECT_TRUE(o.isValid(&why)) << why;
  o.iterations = 0;
  EXPECT_FALSE(o.isValid(&why));
  EXPECT_NE(why.find("iterations"), std::string::npos);
  o = FitterOptions{};
  o.beta = -1;
  EXPECT_FALSE(o.isValid(&why));
  EXPECT_NE(why.find("beta"), std::string::npos);
  o = FitterOptions{};
  o.min_radius = 0.6;
  EXPECT_FALSE(o.isValid(nullptr));
  o = FitterOptions{};
  o.inlier_threshold = std::nan("");
  EXPECT_FALSE(o.isValid(nullptr));
  EXPECT_THROW(fitScene(PointCloudScene{}, o), InputError);
}

TEST(PrimitiveFitter, ClearViewOfABox) {
  synthetic::SceneBuilder builder;
  const int id = builder.addBoxOnTable(Eigen::Vector3d(0.12, 0.08, 0.15), 0.0, 0.0, 30 * kDeg);
  const Rendered r =
      render(builder, Eigen::Vector3d(0.05, -0.65, 0.55), Eigen::Vector3d(0.0, 0.0, 0.06));
  FitterOptions options;
  const ProbabilisticScene fit = fitScene(r.scene, options);
  const ObjectDistribution& o = objectWithId(fit, id);
  ASSERT_TRUE(o.fit) << o.problem;
  EXPECT_GE(o.distribution.probability(PrimitiveType::kBox), 0.9);
  const Box mean = *o.distribution.mean(PrimitiveType::kBox).box();
  const Box truth = detail::alignBox(*r.truth_C.objects[0].primitive.box(), mean.R_CB);
  EXPECT_LT((mean.center - truth.center).norm(), 0.005);
  EXPECT_LT(mean.R_CB.angularDistance(truth.R_CB), 5 * kDeg);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mean.size[k], truth.size[k], 0.005) << "edge " << k;
  // Resting on the table: the mean touches it.
  EXPECT_NEAR(lowestHeight(mean, fit.table), 0.0, 0.005);
  ASSERT_TRUE(o.best.has_value());
  EXPECT_EQ(o.best->type(), PrimitiveType::kBox);
}

TEST(PrimitiveFitter, ClearViewOfAnUprightCylinder) {
  synthetic::SceneBuilder builder;
  const int id = builder.addUprightCylinderOnTable(0.04, 0.12, 0.0, 0.0);
  const Rendered r =
      render(builder, Eigen::Vector3d(0.0, -0.6, 0.5), Eigen::Vector3d(0.0, 0.0, 0.06));
  const ProbabilisticScene fit = fitScene(r.scene, FitterOptions{});
  const ObjectDistribution& o = objectWithId(fit, id);
  ASSERT_TRUE(o.fit) << o.problem;
  EXPECT_GE(o.distribution.probability(PrimitiveType::kCylinder), 0.9);
  const Cylinder mean = *o.distribution.mean(PrimitiveType::kCylinder).cylinder();
  const Cylinder& truth = *r.truth_C.objects[0].primitive.cylinder();
  EXPECT_LT((mean.center - truth.center).norm(), 0.005);
  EXPECT_LT(angleBetweenAxes(mean.axis, truth.axis), 5 * kDeg);
  EXPECT_NEAR(mean.radius, truth.radius, 0.005);
  EXPECT_NEAR(mean.height, truth.height, 0.005);
  EXPECT_NEAR(lowestHeight(mean, fit.table), 0.0, 0.005);
  // The mean axis points up (canonical form).
  EXPECT_GT(mean.axis.dot(fit.table.normal), 0.0);
}

// A can standing on a board on a box (the paper's Fig. 5): the can's bottom is hidden, but it
// cannot extend into the board below it, whose volume is observed. Without that bound the
// hidden cap would reach down through the board and the box towards the table.
TEST(PrimitiveFitter, HiddenExtentStopsAtTheObservedVolumeOfAnotherObject) {
  synthetic::SceneBuilder builder;
  const int base = builder.addBoxOnTable({0.12, 0.12, 0.15}, 0.0, 0.0);
  const int board = builder.addBoxOn(base, {0.28, 0.08, 0.02}, 0.0, 0.0);
  const int can = builder.addUprightCylinderOn(board, 0.035, 0.12, -0.10, 0.0);
  const Rendered r =
      render(builder, Eigen::Vector3d(0.0, -0.7, 0.6), Eigen::Vector3d(0.0, 0.0, 0.15));
  const ProbabilisticScene fit = fitScene(r.scene, FitterOptions{});
  const ObjectDistribution& o = objectWithId(fit, can);
  ASSERT_TRUE(o.fit) << o.problem;
  ASSERT_GE(o.distribution.probability(PrimitiveType::kCylinder), 0.9);
  const Cylinder mean = *o.distribution.mean(PrimitiveType::kCylinder).cylinder();
  EXPECT_NEAR(mean.height, 0.12, 0.01);
  // Sizes drawn from the distribution stay near the true height too (no spread into the board).
  Rng rng(3);
  double max_height = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Primitive p = o.distribution.sample(rng);
    if (const Cylinder* c = p.cylinder()) max_height = std::max(max_height, c->height);
  }
  EXPECT_LT(max_height, 0.14);
}

TEST(PrimitiveFitter, ClearViewOfALyingCylinder) {
  synthetic::SceneBuilder builder;
  const int id = builder.addLyingCylinderOnTable(0.035, 0.16, 0.0, 0.0, 10 * kDeg);
  const Rendered r =
      render(builder, Eigen::Vector3d(0.1, -0.6, 0.45), Eigen::Vector3d(0.0, 0.0, 0.03));
  const ProbabilisticScene fit = fitScene(r.scene, FitterOptions{});
  const ObjectDistribution& o = objectWithId(fit, id);
  ASSERT_TRUE(o.fit) << o.problem;
  EXPECT_GE(o.distribution.probability(PrimitiveType::kCylinder), 0.9);
  const Cylinder mean = *o.distribution.mean(PrimitiveType::kCylinder).cylinder();
  const Cylinder& truth = *r.truth_C.objects[0].primitive.cylinder();
  EXPECT_LT((mean.center - truth.center).norm(), 0.005);
  EXPECT_LT(angleBetweenAxes(mean.axis, truth.axis), 5 * kDeg);
  EXPECT_NEAR(mean.radius, truth.radius, 0.005);
  EXPECT_NEAR(mean.height, truth.height, 0.005);
}

TEST(PrimitiveFitter, ClearViewOfASphere) {
  synthetic::SceneBuilder builder;
  const int id = builder.addSphereOnTable(0.06, 0.0, 0.0);
  const Rendered r =
      render(builder, Eigen::Vector3d(0.0, -0.6, 0.5), Eigen::Vector3d(0.0, 0.0, 0.06));
  const ProbabilisticScene fit = fitScene(r.scene, FitterOptions{});
  const ObjectDistribution& o = objectWithId(fit, id);
  ASSERT_TRUE(o.fit) << o.problem;
  EXPECT_GE(o.distribution.probability(PrimitiveType::kSphere), 0.9);
  const Sphere mean = *o.distribution.mean(PrimitiveType::kSphere).sphere();
  const Sphere& truth = *r.truth_C.objects[0].primitive.sphere();
  EXPECT_LT((mean.center - truth.center).norm(), 0.005);
  EXPECT_NEAR(mean.radius, truth.radius, 0.005);
}

// A box seen from the front only: its depth is hidden and must be the uncertain extent.
TEST(PrimitiveFitter, HiddenExtentOfABoxSeenFromOneSideHasTheLargestVariance) {
  synthetic::SceneBuilder builder;
  const int id = builder.addBoxOnTable(Eigen::Vector3d(0.10, 0.10, 0.20), 0.0, 0.0, 0.0);
  // Eye below the top of the box, straight in front of it: only the front face is visible.
  const Eigen::Vector3d eye_W(0.0, -0.7, 0.14);
  const Rendered r = render(builder, eye_W, Eigen::Vector3d(0.0, 0.0, 0.08));
  const ProbabilisticScene fit = fitScene(r.scene, FitterOptions{});
  const ObjectDistribution& o = objectWithId(fit, id);
  ASSERT_TRUE(o.fit) << o.problem;
  ASSERT_GE(o.distribution.probability(PrimitiveType::kBox), 0.9);
  const TypeGaussian& g = *o.distribution.gaussian(PrimitiveType::kBox);
  const Box mean = *Primitive::fromState(PrimitiveType::kBox, g.mean).box();
  // The viewing direction (world y) in the camera frame.
  const Eigen::Isometry3d X_WC = synthetic::lookAt(eye_W, Eigen::Vector3d(0.0, 0.0, 0.08));
  const Eigen::Vector3d depth_C = X_WC.linear().transpose() * Eigen::Vector3d::UnitY();
  int hidden;
  (mean.R_CB.toRotationMatrix().transpose() * depth_C).cwiseAbs().maxCoeff(&hidden);
  const double var_hidden = g.covariance(7 + hidden, 7 + hidden);
  for (int k = 0; k < 3; ++k) {
    if (k == hidden) continue;
    EXPECT_GT(var_hidden, 10.0 * g.covariance(7 + k, 7 + k)) << "visible edge " << k;
  }
  // The hidden extent spreads over centimetres; the visible ones stay at the truth.
  EXPECT_GT(std::sqrt(var_hidden), 0.01);
  for (int k = 0; k < 3; ++k) {
    if (k == hidden) continue;
    EXPECT_LT(std::sqrt(g.covariance(7 + k, 7 + k)), 0.005) << "visible edge " << k;
  }
}

// The base of the paper's Fig. 5 (as in the bundled example): a box standing on the table, seen
// from the front and above with a board lying on it, so its depth is hidden. Its hypotheses lean
// by fractions of a degree, which tilts the hidden back face slightly downwards; that must not
// pin the face because its bottom edge lies on the table (it did: the mean depth was 3 cm of 9).
TEST(PrimitiveFitter, HiddenDepthOfABoxOnTheTableIsNotPinnedByItsLean) {
  synthetic::SceneBuilder builder(1.0, 0.7);
  const int base = builder.addBoxOnTable({0.09, 0.09, 0.15}, -0.05, 0.05);
  const int board = builder.addBoxOn(base, {0.28, 0.08, 0.02}, 0.09, 0.0);
  builder.addUprightCylinderOn(board, 0.035, 0.12, -0.10, 0.0);
  const Eigen::Vector3d eye_W(0.0, -0.75, 0.55), target_W(0.0, 0.0, 0.06);
  const Rendered r = render(builder, eye_W, target_W);
  const ProbabilisticScene fit = fitScene(r.scene, FitterOptions{});
  const ObjectDistribution& o = objectWithId(fit, base);
  ASSERT_TRUE(o.fit) << o.problem;
  ASSERT_GE(o.distribution.probability(PrimitiveType::kBox), 0.9);
  const Box mean = *o.distribution.mean(PrimitiveType::kBox).box();
  // The horizontal viewing direction (world y) in the camera frame.
  const Eigen::Isometry3d X_WC = synthetic::lookAt(eye_W, target_W);
  const Eigen::Vector3d depth_C = X_WC.linear().transpose() * Eigen::Vector3d::UnitY();
  int hidden;
  (mean.R_CB.toRotationMatrix().transpose() * depth_C).cwiseAbs().maxCoeff(&hidden);
  // Hidden: spread uniformly up to the free-space bound, so the mean is well past the 1 cm of
  // the visible front and near the truth (9 cm).
  EXPECT_GT(mean.size[hidden], 0.06);
  EXPECT_LT(mean.size[hidden], 0.12);
}

// A board leaning sideways in the plane of the one face the camera sees (as against a
// neighbour): the face's normal does not show the lean, its outline does. The fit must lean with
// it (it was fitted upright, 5 cm wide instead of 7, and lost its support edge), while a box
// standing upright seen the same way stays upright.
TEST(PrimitiveFitter, BoardLeaningInThePlaneOfItsOnlyVisibleFaceKeepsItsLean) {
  const double lean = 22.0 * kDeg;
  const Eigen::Vector3d size(0.07, 0.025, 0.16);
  for (const double tilt : {lean, 0.0}) {
    synthetic::SceneBuilder builder;
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.linear() = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()).toRotationMatrix();
    X_WB.translation() = Eigen::Vector3d(
        0.0, 0.0, 0.5 * (size.z() * std::cos(tilt) + size.x() * std::sin(tilt)));
    const int id = builder.addBox(size, X_WB);
    const Eigen::Vector3d eye_W(0.0, -0.7, 0.12), target_W(0.0, 0.0, 0.08);
    const Rendered r = render(builder, eye_W, target_W);
    const ProbabilisticScene fit = fitScene(r.scene, FitterOptions{});
    const ObjectDistribution& o = objectWithId(fit, id);
    ASSERT_TRUE(o.fit) << o.problem;
    ASSERT_GE(o.distribution.probability(PrimitiveType::kBox), 0.9);
    const Box mean = *o.distribution.mean(PrimitiveType::kBox).box();
    const Eigen::Matrix3d R = mean.R_CB.toRotationMatrix();
    // The box axis nearest to the table normal is the board's long axis.
    int axis;
    (R.transpose() * r.scene.table.normal).cwiseAbs().maxCoeff(&axis);
    EXPECT_NEAR(angleBetweenAxes(R.col(axis), r.scene.table.normal), tilt, 3.0 * kDeg)
        << "tilt " << tilt / kDeg << " deg";
    EXPECT_NEAR(mean.size[axis], size.z(), 0.015);
    // The in-plane width (the other axis across the line of sight) is the board's 7 cm.
    const Eigen::Isometry3d X_WC = synthetic::lookAt(eye_W, target_W);
    const Eigen::Vector3d depth_C = X_WC.linear().transpose() * Eigen::Vector3d::UnitY();
    int hidden;
    (R.transpose() * depth_C).cwiseAbs().maxCoeff(&hidden);
    ASSERT_NE(hidden, axis);
    EXPECT_NEAR(mean.size[3 - axis - hidden], size.x(), 0.01);
  }
}

// A camera nearly straight above a tall box sees its top face and its sides at a grazing angle
// (clutter synth009 of the trials: a box on a board, seen from above, perceived as a 1.5 cm slab
// floating 10 cm above the board, so the board's counterweight was missed). A side fitted a
// millimetre outside the true one must not see the table far below through its continuation:
// the hidden bottom may reach down (the points cannot tell how far; the table bounds it).
TEST(PrimitiveFitter, BoxSeenFromStraightAboveKeepsItsHiddenBottomOpen) {
  const Eigen::Vector3d size(0.076, 0.048, 0.114);
  synthetic::SceneBuilder builder;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0.0, 0.0, 0.5 * size.z());
  const int id = builder.addBox(size, X_WB);
  const Eigen::Vector3d eye_W(0.02, 0.06, 1.05), target_W(0.0, 0.0, 0.0);
  const Rendered r = render(builder, eye_W, target_W);
  const ProbabilisticScene fit = fitScene(r.scene, FitterOptions{});
  const ObjectDistribution& o = objectWithId(fit, id);
  ASSERT_TRUE(o.fit) << o.problem;
  ASSERT_GE(o.distribution.probability(PrimitiveType::kBox), 0.9);
  const Box mean = *o.distribution.mean(PrimitiveType::kBox).box();
  int axis;
  (mean.R_CB.toRotationMatrix().transpose() * r.scene.table.normal).cwiseAbs().maxCoeff(&axis);
  // Uniform between the seen top (a few mm) and the table: a mean near half the height (it was
  // 0.8 cm when the grazing sides saw the table through a test point just outside them).
  EXPECT_GT(mean.size[axis], 0.35 * size.z());
  EXPECT_LT(mean.size[axis], size.z() + 0.01);
}

TEST(PrimitiveFitter, ObjectsWithTooFewPointsAreUnfitWithTheReason) {
  ObjectPoints few;
  few.id = 5;
  for (int i = 0; i < 10; ++i) few.points.emplace_back(0.01f * i, 0.0f, 1.0f + 0.001f * i);
  Table table;
  table.normal = Eigen::Vector3d(0, -1, 0);
  table.offset = 0.3;
  Rng rng(1);
  const ObjectDistribution o =
      fitObject(few, table, Eigen::Vector3d(0, 9.81, 0), FitterOptions{}, rng);
  EXPECT_FALSE(o.fit);
  EXPECT_EQ(o.id, 5);
  EXPECT_EQ(o.point_count, 10);
  EXPECT_NE(o.problem.find("10 points"), std::string::npos) << o.problem;
}

TEST(PrimitiveFitter, CollinearObjectIsUnfitNotACrash) {
  ObjectPoints line;
  line.id = 3;
  for (int i = 0; i < 200; ++i)
    line.points.emplace_back(-0.1f + 0.001f * i, 0.05f, 1.0f);  // a line of points
  Table table;
  table.normal = Eigen::Vector3d(0, -1, 0);
  table.offset = 0.3;
  Rng rng(1);
  FitterOptions options;
  options.iterations = 50;
  ObjectFitSummary summary;
  const ObjectDistribution o =
      fitObject(line, table, Eigen::Vector3d(0, 9.81, 0), options, rng, nullptr, &summary);
  EXPECT_FALSE(o.fit);
  EXPECT_FALSE(o.problem.empty());
  EXPECT_EQ(summary.problem, o.problem);
}

TEST(PrimitiveFitter, OneBadObjectDoesNotStopTheOthers) {
  synthetic::SceneBuilder builder;
  const int box = builder.addBoxOnTable(Eigen::Vector3d(0.1, 0.1, 0.1), -0.1, 0.0, 0.0);
  const int sphere = builder.addSphereOnTable(0.05, 0.12, 0.0);
  Rendered r = render(builder, Eigen::Vector3d(0.0, -0.6, 0.5), Eigen::Vector3d(0.0, 0.0, 0.05));
  ObjectPoints tiny;
  tiny.id = 9;
  tiny.points.assign(5, Eigen::Vector3f(0.0f, 0.0f, 1.0f));
  r.scene.objects.push_back(tiny);
  FitSummary summary;
  const ProbabilisticScene fit = fitScene(r.scene, FitterOptions{}, &summary);
  ASSERT_EQ(fit.objects.size(), 3u);
  EXPECT_TRUE(objectWithId(fit, box).fit);
  EXPECT_TRUE(objectWithId(fit, sphere).fit);
  EXPECT_FALSE(objectWithId(fit, 9).fit);
  EXPECT_NE(summary.BriefReport().find("unfit"), std::string::npos);
}

TEST(PrimitiveFitter, ResultDoesNotDependOnTheThreadCount) {
  synthetic::SceneBuilder builder;
  builder.addBoxOnTable(Eigen::Vector3d(0.1, 0.06, 0.1), -0.12, 0.0, 0.2);
  builder.addUprightCylinderOnTable(0.03, 0.1, 0.0, 0.05);
  builder.addSphereOnTable(0.04, 0.12, 0.0);
  const Rendered r =
      render(builder, Eigen::Vector3d(0.0, -0.6, 0.5), Eigen::Vector3d(0.0, 0.0, 0.05));
  FitterOptions options;
  options.iterations = 80;
  options.threads = 1;
  const nlohmann::json one = toJson(fitScene(r.scene, options));
  options.threads = 3;
  const nlohmann::json three = toJson(fitScene(r.scene, options));
  EXPECT_EQ(one.dump(), three.dump());
  options.seed = 2;
  EXPECT_NE(one.dump(), toJson(fitScene(r.scene, options)).dump());
}

}  // namespace
}  // namespace cairn::perception
