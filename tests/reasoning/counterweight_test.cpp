// A counterweight (support_analysis.h, steq-sp's local removal test): a board lies on a block
// and overhangs it; a block on the board above the supporting block holds it level, a small box
// on the overhanging end adds to the tipping. Removing the counterweight tips the board, so it
// supports the board (and the board carries it: a mutual pair); removing the small box does
// not. The small box rests on the board: in the local removal test it must move with its
// weight, not be held fixed (a fixed box pressing on the board held it level by friction).
#include <gtest/gtest.h>

#include "cairn/reasoning/support_analysis.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/scene_builder.h"
#include "reasoning/rendered_fit.h"

namespace cairn::reasoning {
namespace {

struct Counterweight {
  Scene scene;
  int block = 0, board = 0, weight = 0, end = 0;
};

// Block 8 x 12 x 8 cm at the origin; board 24 x 10 x 3 cm on it, its centre 5.5 cm beyond the
// block's centre along x (1.5 cm beyond the block's edge, the pivot); counterweight 6 x 8 x 10
// cm above the block's centre; a 6 x 5 x 3 cm box on the board 8 cm out. Uniform density:
// about the pivot the board (720 cm^3, 1.5 cm out) and the end box (90 cm^3, 4 cm out) tip
// with 1440 cm^4, the counterweight (480 cm^3, 4 cm in) holds with 1920.
Counterweight counterweight() {
  synthetic::SceneBuilder b;
  Counterweight c;
  c.block = b.addBoxOnTable({0.08, 0.12, 0.08}, 0.0, 0.0);
  c.board = b.addBoxOn(c.block, {0.24, 0.10, 0.03}, 0.055, 0.0);
  c.weight = b.addBoxOn(c.board, {0.06, 0.08, 0.10}, -0.055, 0.0);
  c.end = b.addBoxOn(c.board, {0.06, 0.05, 0.03}, 0.025, 0.0);
  c.scene = b.scene();
  return c;
}

TEST(Counterweight, RemovingItTipsTheBoardRemovingTheEndBoxDoesNot) {
  const Counterweight c = counterweight();
  for (SupportMethod method : {SupportMethod::kSupportPolygon, SupportMethod::kStaticEquilibrium}) {
    SCOPED_TRACE(toString(method));
    SupportAnalysisOptions o;
    o.method = method;
    const SupportRelation r = analyzeSupport(c.scene, o);
    EXPECT_TRUE(r.supports(c.weight, c.board)) << "the counterweight holds the board";
    EXPECT_TRUE(r.supports(c.board, c.weight));
    EXPECT_TRUE(r.supports(c.board, c.end));
    EXPECT_TRUE(r.supports(c.block, c.board));
    EXPECT_FALSE(r.supports(c.end, c.board)) << "without the end box the board stands better";
    const ObjectSupport* board = r.find(c.board);
    ASSERT_NE(board, nullptr);
    EXPECT_TRUE(board->motionless);
    if (method == SupportMethod::kSupportPolygon) {
      EXPECT_TRUE(board->outside_support_polygon);
    }
  }
}

// The scene rendered from the front, above the overhang, fitted and turned into the standing
// posterior's support graph.
TEST(Counterweight, RenderedTheCounterweightSupportsTheBoard) {
  const Counterweight c = counterweight();
  const Eigen::Isometry3d X_WC =
      synthetic::lookAt(Eigen::Vector3d(0.15, -0.55, 0.45), Eigen::Vector3d(0.04, 0.0, 0.08));
  const perception::ProbabilisticScene fitted =
      testing::renderAndFit(c.scene, X_WC, 7, "counterweight");
  ASSERT_EQ(fitted.objects.size(), 4u);
  for (const auto& o : fitted.objects) ASSERT_TRUE(o.fit) << o.id << ": " << o.problem;
  SupportGraphOptions options;
  options.samples = 100;
  options.seed = 5;
  const SupportGraph g = estimateSupportGraph(fitted, options);
  EXPECT_GE(g.probability(c.weight, c.board), 0.9);
  EXPECT_GE(g.probability(c.board, c.weight), 0.9);
  EXPECT_GE(g.probability(c.block, c.board), 0.9);
  EXPECT_LT(g.probability(c.end, c.board), 0.5);
}

}  // namespace
}  // namespace cairn::reasoning
