// Objects the camera sees only in part, under or beside an occluder (issues 18 / 19, the clearing
// trials' missed edges): the hidden extents of their fits must be able to reach what they touch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_builder.h"

namespace cairn::perception {
namespace {

struct Rendered {
  PointCloudScene scene;  // as perception sees it
  Eigen::Isometry3d X_WC;
};

Rendered render(const synthetic::SceneBuilder& builder, const Eigen::Vector3d& eye_W,
                const Eigen::Vector3d& target_W) {
  Rendered r;
  r.X_WC = synthetic::lookAt(eye_W, target_W);
  Rng rng(7);
  PointCloud cloud = synthetic::renderScene(builder.scene(), r.X_WC, synthetic::CameraIntrinsics{},
                                            synthetic::RenderOptions{}, rng);
  r.scene = makeScene(std::move(cloud), "synthetic", SceneLoadOptions{});
  return r;
}

const ObjectDistribution& objectWithId(const ProbabilisticScene& s, int id) {
  for (const ObjectDistribution& o : s.objects)
    if (o.id == id) return o;
  throw std::logic_error("no object " + std::to_string(id));
}

// The corners of a box (frame C) moved by X_WC: in frame W (identity: in frame C).
std::vector<Eigen::Vector3d> cornersW(const Box& b, const Eigen::Isometry3d& X_WC) {
  std::vector<Eigen::Vector3d> out;
  const Eigen::Matrix3d R = b.R_CB.toRotationMatrix();
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d s((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
    out.push_back(X_WC * (b.center + R * s.cwiseProduct(b.size)));
  }
  return out;
}

// A box taller than the 15 cm cap of hidden extents, seen from above: only its top face has
// points (hard synth005 of the trials: its fit floated 8 cm over the table in every draw, so the
// board leaning on it was not seen to depend on it). A face pointing down is bounded by the
// table, not by the cap: the reach alternative of its hidden bottom stands on the table.
TEST(OccludedFit, TallBoxSeenFromAboveReachesTheTableBeyondTheCap) {
  const Eigen::Vector3d size(0.20, 0.24, 0.237);
  synthetic::SceneBuilder builder;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0.0, 0.0, 0.5 * size.z());
  const int id = builder.addBox(size, X_WB);
  const Rendered r = render(builder, Eigen::Vector3d(0.01, 0.02, 1.2), Eigen::Vector3d::Zero());
  FitterOptions options;
  ASSERT_GT(size.z(), options.max_hidden_extension);
  const ProbabilisticScene fit = fitScene(r.scene, options);
  const ObjectDistribution& o = objectWithId(fit, id);
  ASSERT_TRUE(o.fit) << o.problem;
  ASSERT_GE(o.distribution.probability(PrimitiveType::kBox), 0.9);
  const std::optional<TypeGaussian>& reach = o.distribution.reachGaussian(PrimitiveType::kBox);
  ASSERT_TRUE(reach.has_value()) << "no reach alternative of the hidden bottom";
  const Box mean = *Primitive::fromState(PrimitiveType::kBox, reach->mean).box();
  double lowest = 1e9;
  for (const Eigen::Vector3d& c : cornersW(mean, r.X_WC)) lowest = std::min(lowest, c.z());
  // Capped at 15 cm below the seen top, the bottom would float ~9 cm over the table.
  EXPECT_LT(lowest, 0.01);
  EXPECT_GT(lowest, -0.01);
}

// A block under the end of a plank (clutter 2 synth010 of the trials): the camera sees only the
// strip of its top face that sticks out beyond the plank's end, 1-1.5 cm wide. The strip's
// points lie within the inlier band of the top face's plane and of the strip's narrow sides
// alike; counted as points on the side toward the plank, they made that side "observed", so the
// fit could not extend under the plank and the plank's support was missed. Points within the
// bands of two faces are evidence of neither: the side toward the plank stays hidden and the fit
// may reach under the plank.
TEST(OccludedFit, BlockUnderAPlankSeenAsAStripReachesUnderThePlank) {
  synthetic::SceneBuilder builder;
  const Eigen::Vector3d block(0.072, 0.052, 0.066), plank(0.115, 0.246, 0.021);
  const double stick_out = 0.015;  // of the block beyond the plank's end, along -y
  const double block_y = -0.5 * plank.y() + 0.5 * block.y() - stick_out;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.0, block_y, 0.5 * block.z());
  const int far_block = builder.addBox(block, X);
  X.translation() = Eigen::Vector3d(0.0, -block_y, 0.5 * block.z());
  builder.addBox(block, X);
  X.translation() = Eigen::Vector3d(0.0, 0.0, block.z() + 0.5 * plank.z());
  builder.addBox(plank, X);
  // Camera above the near end, looking down over the plank toward its far end.
  const Rendered r =
      render(builder, Eigen::Vector3d(0.03, 0.15, 1.19), Eigen::Vector3d(-0.10, -0.20, 0.0));
  const ProbabilisticScene fit = fitScene(r.scene, FitterOptions{});
  const ObjectDistribution& o = objectWithId(fit, far_block);
  ASSERT_TRUE(o.fit) << o.problem;
  ASSERT_GE(o.distribution.probability(PrimitiveType::kBox), 0.9);
  const double plank_end = -0.5 * plank.y();
  // The seen strip ends at the plank's end (less its shadow); the block goes on under the plank
  // for block.y() - stick_out = 3.7 cm.
  const Box best = *o.best->box();
  double reach_best = -1e9;
  for (const Eigen::Vector3d& c : cornersW(best, r.X_WC)) reach_best = std::max(reach_best, c.y());
  ASSERT_LT(reach_best, plank_end + 0.005) << "the strip is not hidden by the plank";
  const Box mean = *o.distribution.mean(PrimitiveType::kBox).box();
  double reach = -1e9;
  for (const Eigen::Vector3d& c : cornersW(mean, r.X_WC)) reach = std::max(reach, c.y());
  EXPECT_GT(reach - plank_end, 0.01) << "the fit does not reach under the plank";
  EXPECT_LT(reach - plank_end, block.y() + 0.15);
}

// A post under a plank (clutter synth003 of the trials: the cylinder 8 under the plank 9, whose
// fit's bottom did not reach down, so the plank's support was missed): the plank, narrower than
// the cylinder, hides the middle of its top cap, and the camera, nearly above it, sees its side
// at a grazing angle, with no points on it; it sees two parts of the cap beside the plank. Two
// causes stopped the hidden bottom halfway: the side counted as observed whatever its points (so
// the missing pixels of the grazing side counted as seen through), and its test points lay on
// the fitted side, whose centre and radius such points give a few millimetres off. Now the side
// is observed only with points away from a seen cap's rim, and is tested `margin` inside (as a
// box face's strips are): the best upright cylinder hypotheses' hidden bottoms reach the table.
TEST(OccludedFit, PostUnderAPlankSeenAsTwoPartsOfItsCapReachesTheTable) {
  synthetic::SceneBuilder builder;
  const double radius = 0.030, height = 0.118;
  const Eigen::Vector2d a(0.044, 0.161), b(-0.085, 0.227);
  const int post = builder.addUprightCylinderOnTable(radius, height, b.x(), b.y());
  builder.addUprightCylinderOnTable(radius, height, a.x(), a.y());
  const Eigen::Vector2d along = (b - a).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(std::atan2(along.y(), along.x()), Eigen::Vector3d::UnitZ())
                   .toRotationMatrix();
  const Eigen::Vector2d mid = 0.5 * (a + b);
  X.translation() = Eigen::Vector3d(mid.x(), mid.y(), height + 0.0115);
  builder.addBox(Eigen::Vector3d(0.177, 0.046, 0.023), X);
  const Rendered r = render(builder, Eigen::Vector3d(-0.065, 0.31, 1.186),
                            Eigen::Vector3d(0.10, -0.08, 0.0));
  const ObjectPoints* points = nullptr;
  for (const ObjectPoints& o : r.scene.objects)
    if (o.id == post) points = &o;
  ASSERT_NE(points, nullptr);
  double top = 1e9;  // lowest point seen, m above the table
  for (const Eigen::Vector3f& p : points->points) top = std::min(top, r.scene.table.height(p.cast<double>()));
  ASSERT_GT(top, height - 0.02) << "more than the cap is seen";
  const DepthImage depth = DepthImage::fromCloud(r.scene.cloud);
  FitterOptions options;
  Rng rng(splitSeed(options.seed, static_cast<std::uint64_t>(post)));
  const auto hypotheses = generateHypotheses(*points, r.scene.table, r.scene.gravity, options, rng,
                                             &depth);
  std::vector<const Hypothesis*> cylinders;
  // The upright readings (a cap seen from above also fits the side of a lying cylinder).
  for (const Hypothesis& h : hypotheses[static_cast<int>(PrimitiveType::kCylinder)])
    if (std::abs(h.primitive.cylinder()->axis.dot(r.scene.table.normal)) > std::cos(0.1))
      cylinders.push_back(&h);
  ASSERT_GE(cylinders.size(), 5u);
  std::sort(cylinders.begin(), cylinders.end(),
            [](const Hypothesis* x, const Hypothesis* y) { return x->sse < y->sse; });
  int reaching = 0;
  for (std::size_t i = 0; i < 5; ++i)
    for (const HiddenExtent& e : cylinders[i]->hidden)
      if (e.direction_C.dot(r.scene.table.normal) < -0.9 && e.surface) ++reaching;
  EXPECT_EQ(reaching, 5) << "of the 5 best cylinder hypotheses, the hidden bottoms reaching the table";
}

// A block under a plank of which the camera sees only the bottom strip of one side, under the
// plank's edge (hard 2 synth006 of the trials, 61 points, 0.9 cm tall). The box hypotheses of
// such a strip took its normal from the three sampled points' normals, each from a few noisy
// neighbours: tilted 13-17 degrees back, the extended box leant on the plank in the samples,
// and the graph had the plank supporting the block (P 0.88, a wrong edge the planner refused
// on). A face seen alone keeps the upright normal unless its points say it tilts by more than
// the noise band: the fit stands upright.
TEST(OccludedFit, BlockUnderAPlankSeenAsTheStripOfASideStandsUpright) {
  synthetic::SceneBuilder builder;
  const double yaw = 107.2 * 3.14159265358979323846 / 180.0;
  auto pose = [&](double x, double y, double z) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X.translation() = Eigen::Vector3d(x, y, z);
    return X;
  };
  builder.addBox(Eigen::Vector3d(0.0336, 0.0493, 0.0408), pose(-0.0126, -0.0077, 0.0204));
  const int block = builder.addBox(Eigen::Vector3d(0.0336, 0.0715, 0.0408), pose(-0.0855, 0.2294, 0.0204));
  builder.addBox(Eigen::Vector3d(0.2673, 0.1103, 0.0222), pose(-0.049, 0.1109, 0.0519));
  const Rendered r =
      render(builder, Eigen::Vector3d(0.321, 0.057, 0.554), Eigen::Vector3d(0.0, 0.113, 0.0));
  const ProbabilisticScene fit = fitScene(r.scene, FitterOptions{});
  const ObjectDistribution& o = objectWithId(fit, block);
  ASSERT_TRUE(o.fit) << o.problem;
  ASSERT_LT(o.point_count, 200) << "more than a strip of the block is seen";
  ASSERT_GE(o.distribution.probability(PrimitiveType::kBox), 0.9);
  auto tilt = [&](const Box& b) {
    const Eigen::Matrix3d R = b.R_CB.toRotationMatrix();
    return std::acos(std::min(1.0, (R.transpose() * r.scene.table.normal).cwiseAbs().maxCoeff()));
  };
  const double deg = 3.14159265358979323846 / 180.0;
  EXPECT_LT(tilt(*o.best->box()), 3.0 * deg);
  EXPECT_LT(tilt(*o.distribution.mean(PrimitiveType::kBox).box()), 3.0 * deg);
}

// A plank lying on two blocks, seen from above (its top face and a strip of its sides): three
// points of its top face also fit the arc of a lying cylinder or a sphere several times its
// thickness, whose lower part goes through the table (clutter 2 synth002 of the trials: a
// lying "cylinder" of radius 5.9 cm under a 2 cm board, standing on the table in every sample,
// was the standing posterior's explanation of the board, so the block under it was not seen to
// carry it). No hypothesis reaches more than the inlier threshold below the table.
TEST(OccludedFit, NoHypothesisOfAPlankGoesThroughTheTable) {
  synthetic::SceneBuilder builder;
  const Eigen::Vector3d block(0.052, 0.075, 0.052), plank(0.066, 0.176, 0.020);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.0, -0.06, 0.5 * block.z());
  builder.addBox(block, X);
  X.translation() = Eigen::Vector3d(0.0, 0.0, block.z() + 0.5 * plank.z());
  const int board = builder.addBox(plank, X);
  X.translation() = Eigen::Vector3d(0.0, 0.06, block.z() + plank.z() + 0.5 * 0.136);
  builder.addBox(Eigen::Vector3d(0.066, 0.048, 0.136), X);
  const Rendered r =
      render(builder, Eigen::Vector3d(0.35, -0.1, 0.75), Eigen::Vector3d(0.0, 0.0, 0.05));
  const ObjectPoints* points = nullptr;
  for (const ObjectPoints& o : r.scene.objects)
    if (o.id == board) points = &o;
  ASSERT_NE(points, nullptr);
  const DepthImage depth = DepthImage::fromCloud(r.scene.cloud);
  FitterOptions options;
  Rng rng(splitSeed(options.seed, static_cast<std::uint64_t>(board)));
  const auto hypotheses =
      generateHypotheses(*points, r.scene.table, r.scene.gravity, options, rng, &depth);
  const Table& t = r.scene.table;
  int count = 0;
  for (const auto& of_type : hypotheses)
    for (const Hypothesis& h : of_type) {
      ++count;
      double lowest;
      if (const Box* b = h.primitive.box()) {
        lowest = 1e9;
        for (const Eigen::Vector3d& c : cornersW(*b, Eigen::Isometry3d::Identity()))
          lowest = std::min(lowest, t.height(c));
      } else if (const Cylinder* c = h.primitive.cylinder()) {
        const double cos_a = std::min(1.0, std::abs(c->axis.normalized().dot(t.normal)));
        lowest = t.height(c->center) - 0.5 * c->height * cos_a -
                 c->radius * std::sqrt(std::max(0.0, 1.0 - cos_a * cos_a));
      } else {
        lowest = t.height(h.primitive.sphere()->center) - h.primitive.sphere()->radius;
      }
      EXPECT_GE(lowest, -options.inlier_threshold - 1e-9)
          << toString(h.primitive.type()) << " hypothesis through the table";
    }
  EXPECT_GT(count, 100);
}

}  // namespace
}  // namespace cairn::perception
