#pragma once
// Test helpers of the removal planner: a probabilistic scene with near-zero covariance around a
// concrete scene, and the paper's Fig. 5 scene.

#include <algorithm>
#include <array>
#include <optional>

#include "cairn/core/scene.h"
#include "cairn/perception/probabilistic_scene.h"
#include "cairn/synthetic/scene_builder.h"

namespace cairn::testing {

// A probabilistic scene whose every object is its primitive with covariance sigma^2 I.
inline perception::ProbabilisticScene nearlyCertain(const Scene& scene, double sigma) {
  perception::ProbabilisticScene ps;
  ps.source = "test";
  ps.table = scene.table;
  ps.gravity = scene.gravity;
  for (const SceneObject& o : scene.objects) {
    perception::ObjectDistribution d;
    d.id = o.id;
    d.point_count = 1000;
    d.fit = true;
    perception::TypeGaussian g;
    g.type = o.primitive.type();
    g.mean = o.primitive.state();
    g.covariance = Eigen::MatrixXd::Identity(g.mean.size(), g.mean.size()) * sigma * sigma;
    g.hypotheses = 100;
    g.effective_samples = 50;
    std::array<double, kPrimitiveTypeCount> p{0, 0, 0};
    p[static_cast<int>(g.type)] = 1.0;
    std::array<std::optional<perception::TypeGaussian>, kPrimitiveTypeCount> gs;
    gs[static_cast<int>(g.type)] = g;
    d.distribution = perception::PrimitiveDistribution(p, gs);
    d.best = o.primitive;
    ps.objects.push_back(d);
  }
  std::sort(ps.objects.begin(), ps.objects.end(),
            [](const auto& a, const auto& b) { return a.id < b.id; });
  return ps;
}

// The paper's Fig. 5: a support box on the table; a light board on it whose centre of mass
// overhangs the support's edge; a heavy can standing on the board's supported end keeps the
// board in place.
struct Fig5 {
  Scene scene;
  int support, board, can;
};
inline Fig5 fig5() {
  synthetic::SceneBuilder b;
  Fig5 f;
  f.support = b.addBoxOnTable({0.2, 0.2, 0.1}, 0.0, 0.0);
  // The board spans x in [0, 0.3] (centre of mass at 0.15, the support ends at 0.1); the can
  // (0.4 kg against the board's 0.24 kg) stands at x = 0.04. Board and support are 2 cm thick
  // so that without the board the can is clear of the support (contact threshold 1 cm).
  f.board = b.addBoxOn(f.support, {0.3, 0.1, 0.02}, 0.15, 0.0);
  f.can = b.addUprightCylinderOn(f.board, 0.04, 0.2, -0.11, 0.0);
  f.scene = b.scene();
  return f;
}

}  // namespace cairn::testing
