// The probabilistic support graph: degenerate distributions reproduce the deterministic answer,
// ambiguous geometry gives 0 < P < 1, estimates converge within binomial bounds, results do
// not depend on the thread count, and the JSON form round-trips.
#include "cairn/reasoning/support_graph.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cairn/core/error.h"
#include "cairn/reasoning/support_graph_io.h"
#include "scene_builders.h"

namespace cairn::reasoning {
namespace {

using Eigen::Vector3d;
using testing::addObject;
using testing::makeBox;
using testing::makeCylinder;
using testing::makeSphere;
using testing::tableScene;

// A probabilistic scene whose objects are Gaussians around the scene's primitives, with
// standard deviation `sigma` on every state coordinate (plus `z_sigma` on the centre's z of
// object `z_object`).
perception::ProbabilisticScene around(const Scene& scene, double sigma, int z_object = -1,
                                      double z_sigma = 0.0) {
  perception::ProbabilisticScene p;
  p.source = "test";
  p.table = scene.table;
  p.gravity = scene.gravity;
  for (const auto& o : scene.objects) {
    const PrimitiveType type = o.primitive.type();
    const int n = stateDimension(type);
    perception::TypeGaussian g;
    g.type = type;
    g.mean = o.primitive.state();
    g.covariance = Eigen::MatrixXd::Identity(n, n) * sigma * sigma;
    if (o.id == z_object) g.covariance(2, 2) = z_sigma * z_sigma;
    g.hypotheses = 10;
    g.effective_samples = 10.0;
    std::array<double, kPrimitiveTypeCount> prob{0.0, 0.0, 0.0};
    prob[static_cast<int>(type)] = 1.0;
    std::array<std::optional<perception::TypeGaussian>, kPrimitiveTypeCount> gs;
    gs[static_cast<int>(type)] = g;
    perception::ObjectDistribution od;
    od.id = o.id;
    od.point_count = 1000;
    od.fit = true;
    od.distribution = perception::PrimitiveDistribution(prob, gs);
    od.best = o.primitive;
    p.objects.push_back(od);
  }
  return p;
}

std::vector<std::pair<std::string, Scene>> deterministicScenes() {
  std::vector<std::pair<std::string, Scene>> scenes;
  {
    Scene s = tableScene();
    addObject(&s, 2, makeBox({0, 0, 0.05}, {0.2, 0.2, 0.1}));
    addObject(&s, 3, makeBox({0.02, 0, 0.15}, {0.1, 0.1, 0.1}));
    addObject(&s, 4, makeBox({0.0, 0.01, 0.24}, {0.08, 0.08, 0.08}));
    scenes.emplace_back("stack of three", s);
  }
  {
    Scene s = tableScene();
    addObject(&s, 2, makeBox({0.075, 0, 0.05}, {0.15, 0.1, 0.1}));
    addObject(&s, 3, makeBox({0.2, 0, 0.11}, {0.4, 0.1, 0.02}));
    addObject(&s, 4, makeBox({0.05, 0, 0.17}, {0.1, 0.1, 0.1}));
    scenes.emplace_back("top-down board", s);
  }
  {
    Scene s = tableScene();
    addObject(&s, 2, makeBox({-0.06, 0, 0.05}, {0.1, 0.1, 0.1}));
    addObject(&s, 3, makeBox({0.06, 0, 0.05}, {0.1, 0.1, 0.1}));
    addObject(&s, 4, makeSphere({0, 0, 0.1 + std::sqrt(0.05 * 0.05 - 0.01 * 0.01)}, 0.05));
    addObject(&s, 5, makeCylinder({0.4, 0, 0.04}, Vector3d::UnitY(), 0.04, 0.2));
    scenes.emplace_back("groove and lying cylinder", s);
  }
  return scenes;
}

TEST(SupportGraph, NearZeroCovarianceReproducesTheDeterministicAnswer) {
  for (const auto& [name, scene] : deterministicScenes()) {
    SCOPED_TRACE(name);
    const perception::ProbabilisticScene p = around(scene, 1e-7);
    SupportGraphOptions options;
    options.samples = 40;
    const SupportGraph g = estimateSupportGraph(p, options);
    const SupportRelation r = analyzeSupport(scene);
    ASSERT_FALSE(r.edges.empty());
    EXPECT_EQ(g.edges.size(), r.edges.size());
    for (const auto& e : r.edges) EXPECT_EQ(g.probability(e.supporter, e.supported), 1.0);
    for (const auto& e : g.edges) EXPECT_TRUE(e.probability == 0.0 || e.probability == 1.0);
    EXPECT_EQ(g.failed_samples, 0);
    const SupportGraph d = deterministicSupportGraph(p, SupportAnalysisOptions{});
    EXPECT_FALSE(d.probabilistic);
    EXPECT_EQ(d.edges.size(), r.edges.size());
  }
}

// Box 3 above box 2 with its height uncertain: it touches (gap < delta = 1 cm) with probability
// Phi((0.01 - 0.008) / 0.004) = Phi(0.5).
Scene uncertainGapScene() {
  Scene s = tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.05}, {0.2, 0.2, 0.1}));
  addObject(&s, 3, makeBox({0, 0, 0.15 + 0.008}, {0.1, 0.1, 0.1}));
  return s;
}
const double kTouchProbability = 0.5 * std::erfc(-0.5 / std::sqrt(2.0));

TEST(SupportGraph, AmbiguousGeometryGivesIntermediateProbabilities) {
  const perception::ProbabilisticScene p = around(uncertainGapScene(), 1e-7, 3, 0.004);
  SupportGraphOptions options;
  options.samples = 200;
  options.standing = false;  // the paper's estimator
  const SupportGraph g = estimateSupportGraph(p, options);
  const double p23 = g.probability(2, 3);
  EXPECT_GT(p23, 0.0);
  EXPECT_LT(p23, 1.0);
  EXPECT_EQ(g.probability(kTableId, 2), 1.0);
  EXPECT_EQ(g.sample_edges.size(), 200u);
  // Conditioned on the scene standing, the draws in which box 3 floats are rejected.
  options.standing = true;
  const SupportGraph rest = estimateSupportGraph(p, options);
  EXPECT_EQ(rest.probability(2, 3), 1.0);
  EXPECT_EQ(rest.samples, 200);
}

TEST(SupportGraph, EstimatesConvergeWithinBinomialBounds) {
  const perception::ProbabilisticScene p = around(uncertainGapScene(), 1e-7, 3, 0.004);
  const double q = kTouchProbability;
  for (int m : {50, 200, 800, 3200}) {
    SupportGraphOptions options;
    options.samples = m;
    options.seed = 7;
    options.standing = false;  // the paper's estimator
    const double estimate = estimateSupportGraph(p, options).probability(2, 3);
    const double bound = 4.0 * std::sqrt(q * (1.0 - q) / m);  // 4 standard errors
    EXPECT_NEAR(estimate, q, bound) << "m = " << m;
  }
}

TEST(SupportGraph, ResultDoesNotDependOnThreadCount) {
  const perception::ProbabilisticScene p = around(uncertainGapScene(), 2e-3, 3, 0.004);
  SupportGraphOptions options;
  options.samples = 120;
  options.seed = 99;
  options.threads = 1;
  const SupportGraph one = estimateSupportGraph(p, options);
  for (int threads : {2, 3}) {
    options.threads = threads;
    const SupportGraph many = estimateSupportGraph(p, options);
    EXPECT_EQ(toJson(one, true).dump(), toJson(many, true).dump()) << threads << " threads";
  }
}

TEST(SupportGraph, SampleScenesCanBeRegenerated) {
  const perception::ProbabilisticScene p = around(uncertainGapScene(), 2e-3, 3, 0.004);
  SupportGraphOptions options;
  options.samples = 30;
  const SupportGraph g = estimateSupportGraph(p, options);
  SupportAnalysisOptions analysis;
  for (int i = 0; i < g.samples; ++i) {
    const SupportRelation r = analyzeSupport(g.sampleScene(i), analysis);
    std::vector<std::pair<int, int>> edges;
    for (const auto& e : r.edges) edges.emplace_back(e.supporter, e.supported);
    EXPECT_EQ(edges, g.sampleEdgePairs(i)) << "sample " << i;
  }
  EXPECT_THROW(g.sampleScene(g.samples), InputError);
}

TEST(SupportGraphIo, JsonRoundTripAndDot) {
  const perception::ProbabilisticScene p = around(uncertainGapScene(), 1e-3, 3, 0.004);
  SupportGraphOptions options;
  options.samples = 25;
  options.seed = 12345678901234567890ull;
  options.standing = false;  // "prob" (prob-rest: standing_test.cpp)
  const SupportGraph g = estimateSupportGraph(p, options);
  for (bool samples : {false, true}) {
    const nlohmann::json j = toJson(g, samples);
    EXPECT_EQ(j["format"], "cairn-support-graph/1");
    EXPECT_EQ(j["method"], "prob");
    const SupportGraph back = supportGraphFromJson(nlohmann::json::parse(j.dump()));
    EXPECT_EQ(back.seed, g.seed);
    EXPECT_EQ(back.samples, g.samples);
    EXPECT_EQ(back.objects, g.objects);
    EXPECT_EQ(back.edges.size(), g.edges.size());
    for (const auto& e : g.edges) {
      EXPECT_DOUBLE_EQ(back.probability(e.supporter, e.supported), e.probability);
    }
    EXPECT_EQ(toJson(back, samples).dump(), j.dump());
    if (samples) {
      EXPECT_EQ(back.sample_edges, g.sample_edges);
    }
  }
  const std::string dot = toDot(g);
  EXPECT_NE(dot.find("digraph"), std::string::npos);
  EXPECT_NE(dot.find("\"table\" -> \"2\" [label=\"1.00\", penwidth=5.00]"), std::string::npos);
  EXPECT_NE(dot.find("\"2\" -> \"3\""), std::string::npos);
}

TEST(SupportGraphIo, MalformedJsonThrowsInputError) {
  const perception::ProbabilisticScene p = around(uncertainGapScene(), 1e-7);
  SupportGraphOptions options;
  options.samples = 5;
  const nlohmann::json good = toJson(estimateSupportGraph(p, options));
  auto broken = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = good;
    edit(j);
    return j;
  };
  EXPECT_NO_THROW(supportGraphFromJson(good));
  EXPECT_THROW(supportGraphFromJson(broken([](auto& j) { j["format"] = "other/1"; })), InputError);
  EXPECT_THROW(supportGraphFromJson(broken([](auto& j) { j["edges"][0]["p"] = 1.5; })), InputError);
  EXPECT_THROW(supportGraphFromJson(broken([](auto& j) { j["edges"][0]["supported"] = 9; })),
               InputError);
  EXPECT_THROW(supportGraphFromJson(broken([](auto& j) { j.erase("scene"); })), InputError);
  EXPECT_THROW(supportGraphFromJson(broken([](auto& j) { j["method"] = "magic"; })), InputError);
  EXPECT_THROW(supportGraphFromJson(nlohmann::json::array()), InputError);
  // A sample's edges must be edges of the graph, each once (they are kept as indices).
  const nlohmann::json with_samples = toJson(estimateSupportGraph(p, options), true);
  EXPECT_NO_THROW(supportGraphFromJson(with_samples));
  auto samples_broken = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = with_samples;
    edit(j);
    return j;
  };
  EXPECT_THROW(supportGraphFromJson(samples_broken([](auto& j) {
                 j["sample_edges"][0].push_back({3, 2});
               })),
               InputError);
  EXPECT_THROW(supportGraphFromJson(samples_broken([](auto& j) {
                 j["sample_edges"][0].push_back(j["sample_edges"][0][0]);
               })),
               InputError);
}

TEST(SupportGraph, BadOptions) {
  const perception::ProbabilisticScene p = around(uncertainGapScene(), 1e-7);
  SupportGraphOptions options;
  options.samples = 0;
  EXPECT_THROW(estimateSupportGraph(p, options), InputError);
  options.samples = 10;
  options.threads = -1;
  EXPECT_THROW(estimateSupportGraph(p, options), InputError);
  perception::ProbabilisticScene no_gravity = p;
  no_gravity.gravity = Vector3d::Zero();
  EXPECT_THROW(estimateSupportGraph(no_gravity, SupportGraphOptions{}), InputError);
}

}  // namespace
}  // namespace cairn::reasoning
