// The removal planner on hand-made primitive scenes (sampled from a probabilistic scene with
// near-zero covariance): the paper's Fig. 5, a stack, a bridge, a leaning pair, objects side by
// side, and random scenes whose every step is re-verified by re-running the equilibrium
// analysis on the remaining scene.
#include "cairn/reasoning/removal_planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>
#include <set>
#include <string>

#include "cairn/core/error.h"
#include "cairn/core/random.h"
#include "cairn/perception/probabilistic_scene.h"
#include "cairn/reasoning/contact_detector.h"
#include "cairn/reasoning/equilibrium_check.h"
#include "cairn/reasoning/equilibrium_model.h"
#include "cairn/reasoning/support_analysis.h"
#include "cairn/reasoning/support_edge_model.h"
#include "cairn/synthetic/scene_builder.h"
#include "reasoning/removal_scenes.h"

namespace cairn::reasoning {
namespace {

using synthetic::SceneBuilder;
using testing::fig5;
using testing::Fig5;
using testing::nearlyCertain;

// m scenes sampled as the support graph samples them: sample i from Rng(splitSeed(seed, i)).
std::vector<Scene> sampleScenes(const Scene& scene, int m, double sigma, std::uint64_t seed) {
  const perception::ProbabilisticScene ps = nearlyCertain(scene, sigma);
  std::vector<Scene> out;
  for (int i = 0; i < m; ++i) {
    Rng rng(splitSeed(seed, static_cast<std::uint64_t>(i)));
    out.push_back(ps.sample(rng));
  }
  return out;
}

// The support-edge model of the samples: the steq-sp analysis of each.
SupportEdgeModel edgeModel(const std::vector<Scene>& samples) {
  std::vector<SampleSupport> per_sample;
  for (const Scene& s : samples) per_sample.push_back(sampleSupportOf(analyzeSupport(s)));
  std::vector<int> ids;
  for (const auto& o : samples[0].objects) ids.push_back(o.id);
  return SupportEdgeModel(ids, per_sample);
}

struct Models {
  std::vector<Scene> samples;
  SupportEdgeModel edges;
  EquilibriumModel equilibrium;
};

Models models(const Scene& scene, int m, std::uint64_t seed = 5, double sigma = 1e-4) {
  std::vector<Scene> samples = sampleScenes(scene, m, sigma, seed);
  SupportEdgeModel edges = edgeModel(samples);
  EquilibriumModel eq(samples);
  return {std::move(samples), std::move(edges), std::move(eq)};
}

// Independent re-verification: the risk of every step by re-running contact detection and the
// equilibrium check on the remaining scene of each sample (objects taken off really removed from
// the scene, braced ones fixed), following the execution model of removal_plan.h.
std::vector<double> reverify(const RemovalPlan& plan, const std::vector<Scene>& samples) {
  auto restricted = [](const Scene& s, const std::set<int>& keep) {
    Scene out = s;
    out.objects.clear();
    for (const auto& o : s.objects) {
      if (keep.count(o.id)) out.objects.push_back(o);
    }
    return out;
  };
  // Not-motionless objects of `scene` with `fixed` held.
  auto moving = [](const Scene& scene, const std::set<int>& fixed) {
    std::set<int> out;
    if (scene.objects.empty()) return out;
    EquilibriumQuery q;
    q.fixed.assign(fixed.begin(), fixed.end());
    const EquilibriumResult r = checkEquilibrium(scene, findContacts(scene), {}, q);
    for (const auto& o : scene.objects) {
      if (!fixed.count(o.id) && !r.motionless(o.id)) out.insert(o.id);
    }
    return out;
  };
  std::vector<double> risk(plan.steps.size(), 0.0);
  for (const Scene& sample : samples) {
    std::set<int> S, H;
    for (const auto& o : sample.objects) S.insert(o.id);
    for (std::size_t k = 0; k < plan.steps.size(); ++k) {
      const RemovalStep& step = plan.steps[k];
      const std::set<int> B(step.brace.begin(), step.brace.end());
      std::set<int> kept;
      for (int h : H) {
        if (B.count(h) || h == step.remove) kept.insert(h);
      }
      const std::set<int> before = moving(restricted(sample, S), H);
      bool lost = false;
      if (kept.size() != H.size()) {
        for (int o : moving(restricted(sample, S), kept)) lost |= !before.count(o);
      }
      std::set<int> after_present = S;
      after_present.erase(step.remove);
      for (int o : moving(restricted(sample, after_present), B)) lost |= !before.count(o);
      if (lost) risk[k] += 1.0 / samples.size();
      S = after_present;
      H = B;
    }
  }
  return risk;
}

std::string describe(const RemovalPlan& plan);

void expectVerified(const RemovalPlan& plan, const std::vector<Scene>& samples) {
  if (std::getenv("CAIRN_TEST_VERBOSE")) std::cerr << describe(plan) << "\n";
  const std::vector<double> risk = reverify(plan, samples);
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    EXPECT_NEAR(risk[k], plan.steps[k].risk, 1e-9)
        << "step " << k << " (remove " << plan.steps[k].remove << ") of the " << plan.model
        << " plan";
  }
}

std::string describe(const RemovalPlan& plan) {
  std::string s;
  for (const auto& step : plan.steps) {
    s += "remove " + std::to_string(step.remove);
    for (int b : step.brace) s += " brace " + std::to_string(b);
    s += " risk " + std::to_string(step.risk) + (step.safe ? "" : " UNSAFE") + " (" + step.reason +
         ")\n";
  }
  return s + (plan.complete ? "complete" : "incomplete");
}

TEST(RemovalPlannerTest, Fig5RetrievingTheCanNeedsTheBoardBraced) {
  const Fig5 f = fig5();
  const Models md = models(f.scene, 40);
  for (const StabilityModel* model : {static_cast<const StabilityModel*>(&md.edges),
                                      static_cast<const StabilityModel*>(&md.equilibrium)}) {
    SCOPED_TRACE(model->name());
    const RemovalPlan plan = planRemoval(*model, RemovalTask::retrieve(f.can));
    SCOPED_TRACE(describe(plan));
    ASSERT_TRUE(plan.complete);
    ASSERT_EQ(plan.steps.size(), 1u);
    EXPECT_EQ(plan.steps[0].remove, f.can);
    EXPECT_EQ(plan.steps[0].brace, std::vector<int>{f.board});
    EXPECT_EQ(plan.steps[0].would_move, std::vector<int>{f.board});
    EXPECT_NEAR(plan.steps[0].would_move_probability[0], 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(plan.steps[0].risk, 0.0);
    EXPECT_NE(plan.steps[0].reason.find("brace"), std::string::npos);
    EXPECT_EQ(plan.held_at_end, std::vector<int>{f.board});
    EXPECT_DOUBLE_EQ(plan.release_risk, 1.0);  // let go, the board tips
    expectVerified(plan, md.samples);

    // One hand: it cannot be done safely; the plan says so and why.
    RemovalPlannerOptions one;
    one.hands = 1;
    const RemovalPlan single = planRemoval(*model, RemovalTask::retrieve(f.can), one);
    SCOPED_TRACE(describe(single));
    EXPECT_FALSE(single.complete);
    ASSERT_FALSE(single.steps.empty());
    EXPECT_FALSE(single.steps.back().safe);
    EXPECT_TRUE(single.steps.back().brace.empty());
    EXPECT_NE(single.steps.back().reason.find("UNSAFE"), std::string::npos);
    EXPECT_FALSE(single.steps.back().at_risk.empty());
    EXPECT_GT(single.steps.back().risk, 0.5);
    expectVerified(single, md.samples);

    // Clearing with two hands: the board is held until it is lifted itself.
    const RemovalPlan clear = planRemoval(*model, RemovalTask::clear());
    SCOPED_TRACE(describe(clear));
    ASSERT_TRUE(clear.complete);
    ASSERT_EQ(clear.steps.size(), 3u);
    EXPECT_EQ(clear.steps[2].remove, f.support);
    EXPECT_DOUBLE_EQ(clear.totalRisk(), 0.0);
    expectVerified(clear, md.samples);
  }
}

TEST(RemovalPlannerTest, StackOfThreeTopFirst) {
  SceneBuilder b;
  const int a = b.addBoxOnTable({0.2, 0.2, 0.1}, 0.0, 0.0);
  const int m = b.addBoxOn(a, {0.15, 0.15, 0.1}, 0.01, 0.0);
  const int t = b.addUprightCylinderOn(m, 0.04, 0.1, -0.01, 0.01);
  const Models md = models(b.scene(), 30);
  for (const StabilityModel* model : {static_cast<const StabilityModel*>(&md.edges),
                                      static_cast<const StabilityModel*>(&md.equilibrium)}) {
    SCOPED_TRACE(model->name());
    const RemovalPlan plan = planRemoval(*model, RemovalTask::clear());
    SCOPED_TRACE(describe(plan));
    ASSERT_TRUE(plan.complete);
    ASSERT_EQ(plan.steps.size(), 3u);
    EXPECT_EQ(plan.steps[0].remove, t);
    EXPECT_EQ(plan.steps[1].remove, m);
    EXPECT_EQ(plan.steps[2].remove, a);
    for (const auto& s : plan.steps) EXPECT_TRUE(s.brace.empty());
    EXPECT_DOUBLE_EQ(plan.totalRisk(), 0.0);
    expectVerified(plan, md.samples);
    // Retrieving the bottom: the two above go first (bracing the middle box while pulling out
    // the bottom one would carry it, which is not a brace).
    const RemovalPlan get = planRemoval(*model, RemovalTask::retrieve(a));
    ASSERT_TRUE(get.complete);
    ASSERT_EQ(get.steps.size(), 3u);
    EXPECT_EQ(get.steps.back().remove, a);
    // Retrieving the top touches nothing else.
    const RemovalPlan top = planRemoval(*model, RemovalTask::retrieve(t));
    ASSERT_EQ(top.steps.size(), 1u);
    EXPECT_EQ(top.steps[0].remove, t);
  }
}

TEST(RemovalPlannerTest, BridgeTopFirst) {
  SceneBuilder b;
  const int l = b.addBoxOnTable({0.1, 0.1, 0.15}, -0.15, 0.0);
  const int r = b.addBoxOnTable({0.1, 0.1, 0.15}, 0.15, 0.0);
  // The board spans x in [-0.2, 0.2]; each leg alone cannot hold it (centre over the gap).
  Box board;
  board.size = {0.4, 0.1, 0.02};
  board.center = {0.0, 0.0, 0.15 + 0.01};
  Scene scene = b.scene();
  scene.objects.push_back({4, board});
  const Models md = models(scene, 30);
  for (const StabilityModel* model : {static_cast<const StabilityModel*>(&md.edges),
                                      static_cast<const StabilityModel*>(&md.equilibrium)}) {
    SCOPED_TRACE(model->name());
    RemovalPlannerOptions one;
    one.hands = 1;
    const RemovalPlan plan = planRemoval(*model, RemovalTask::clear(), one);
    SCOPED_TRACE(describe(plan));
    ASSERT_TRUE(plan.complete);
    ASSERT_EQ(plan.steps.size(), 3u);
    EXPECT_EQ(plan.steps[0].remove, 4);
    EXPECT_EQ(std::set<int>({plan.steps[1].remove, plan.steps[2].remove}), std::set<int>({l, r}));
    expectVerified(plan, md.samples);
    // Retrieving a leg takes the board off first.
    const RemovalPlan get = planRemoval(*model, RemovalTask::retrieve(l), one);
    ASSERT_TRUE(get.complete);
    ASSERT_EQ(get.steps.size(), 2u);
    EXPECT_EQ(get.steps[0].remove, 4);
  }
}

TEST(RemovalPlannerTest, LeaningPairLeaningObjectFirst) {
  SceneBuilder b;
  const int wall = b.addBoxOnTable({0.1, 0.2, 0.3}, 0.0, 0.0);  // +x face at x = 0.05
  // A board leaning against the wall's +x face at 20 degrees from vertical, its lower edge on
  // the table: long axis (-sin, 0, cos), thickness along (cos, 0, sin).
  const double phi = 20.0 * M_PI / 180.0, L = 0.3, t = 0.02;
  Box board;
  board.size = {t, 0.15, L};
  board.R_CB = Eigen::Quaterniond(Eigen::AngleAxisd(-phi, Eigen::Vector3d::UnitY()));
  const Eigen::Matrix3d R = board.R_CB.toRotationMatrix();
  // Place the corner that touches the wall (top, wall side) on the face and the lowest corner on
  // the table.
  double min_z = 1e9, min_x = 1e9;
  for (int sx : {-1, 1}) {
    for (int sz : {-1, 1}) {
      const Eigen::Vector3d c = R * Eigen::Vector3d(sx * t / 2, 0, sz * L / 2);
      min_z = std::min(min_z, c.z());
      min_x = std::min(min_x, c.x());
    }
  }
  board.center = {0.05 - min_x, 0.0, -min_z};
  Scene scene = b.scene();
  scene.objects.push_back({3, board});
  const Models md = models(scene, 30);
  for (const StabilityModel* model : {static_cast<const StabilityModel*>(&md.edges),
                                      static_cast<const StabilityModel*>(&md.equilibrium)}) {
    SCOPED_TRACE(model->name());
    RemovalPlannerOptions one;
    one.hands = 1;
    const RemovalPlan plan = planRemoval(*model, RemovalTask::clear(), one);
    SCOPED_TRACE(describe(plan));
    ASSERT_TRUE(plan.complete);
    ASSERT_EQ(plan.steps.size(), 2u);
    EXPECT_EQ(plan.steps[0].remove, 3);
    EXPECT_EQ(plan.steps[1].remove, wall);
    expectVerified(plan, md.samples);
    // Two hands change nothing: no brace is needed.
    const RemovalPlan two = planRemoval(*model, RemovalTask::clear());
    ASSERT_EQ(two.steps.size(), 2u);
    EXPECT_EQ(two.steps[0].remove, 3);
    EXPECT_TRUE(two.steps[0].brace.empty());
  }
}

TEST(RemovalPlannerTest, SideBySideAnyOrderZeroRisk) {
  SceneBuilder b;
  b.addBoxOnTable({0.1, 0.1, 0.1}, -0.2, 0.0);
  b.addBoxOnTable({0.1, 0.1, 0.1}, -0.1, 0.0);  // touching the first
  b.addUprightCylinderOnTable(0.04, 0.12, 0.1, 0.0);
  b.addSphereOnTable(0.05, 0.3, 0.0);
  const Models md = models(b.scene(), 20);
  for (const StabilityModel* model : {static_cast<const StabilityModel*>(&md.edges),
                                      static_cast<const StabilityModel*>(&md.equilibrium)}) {
    SCOPED_TRACE(model->name());
    RemovalPlannerOptions strict;
    strict.epsilon = 0.0;
    strict.hands = 1;
    const RemovalPlan plan = planRemoval(*model, RemovalTask::clear(), strict);
    ASSERT_TRUE(plan.complete);
    EXPECT_EQ(plan.steps.size(), 4u);
    EXPECT_DOUBLE_EQ(plan.totalRisk(), 0.0);
    // Any order is zero risk: check every first removal.
    for (int id : plan.objects) {
      RemovalPlan forced = plan;
      forced.steps.clear();
      RemovalStep s;
      s.remove = id;
      forced.steps.push_back(s);
      EXPECT_DOUBLE_EQ(verifyRemovalPlan(forced, *model).risk[0], 0.0);
    }
    expectVerified(plan, md.samples);
  }
}

// Random table-top scenes: piles of boxes and cylinders, bridges and Fig. 5 units.
Scene randomScene(std::mt19937_64& rng, int units) {
  SceneBuilder b(2.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double x = -0.9;
  for (int k = 0; k < units; ++k) {
    const double kind = u(rng);
    if (kind < 0.25) {  // bridge
      const double h = 0.08 + 0.05 * u(rng);
      b.addBoxOnTable({0.08, 0.1, h}, x, 0.0);
      b.addBoxOnTable({0.08, 0.1, h}, x + 0.2, 0.0);
      Box board;
      board.size = {0.3, 0.1, 0.02};
      board.center = {x + 0.1, 0.0, h + 0.01};
      const int id = b.addBox(board.size, synthetic::poseXYZYaw(board.center, 0.0));
      if (u(rng) < 0.5) b.addBoxOn(id, {0.06, 0.06, 0.05}, 0.05 * (u(rng) - 0.5), 0.0);
      x += 0.4;
    } else if (kind < 0.4) {  // Fig. 5 unit
      const int s = b.addBoxOnTable({0.2, 0.2, 0.1}, x, 0.0);
      const int board = b.addBoxOn(s, {0.3, 0.1, 0.02}, 0.15, 0.0);
      b.addUprightCylinderOn(board, 0.04, 0.2, -0.11, 0.0);
      x += 0.55;
    } else {  // pile of 1-3
      int top = b.addBoxOnTable({0.1 + 0.05 * u(rng), 0.1 + 0.05 * u(rng), 0.05 + 0.05 * u(rng)}, x,
                                0.0, u(rng));
      const int height = static_cast<int>(u(rng) * 3);
      for (int j = 0; j < height; ++j) {
        top = u(rng) < 0.5 ? b.addBoxOn(top, {0.08, 0.08, 0.06}, 0.02 * (u(rng) - 0.5),
                                        0.02 * (u(rng) - 0.5), u(rng))
                           : b.addUprightCylinderOn(top, 0.035, 0.08, 0.02 * (u(rng) - 0.5), 0.0);
      }
      x += 0.25;
    }
  }
  return b.scene();
}

TEST(RemovalPlannerTest, RandomScenesEveryStepReverified) {
  std::mt19937_64 rng(31);
  for (int trial = 0; trial < 4; ++trial) {
    const Scene scene = randomScene(rng, 3);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", " + std::to_string(scene.objects.size()) +
                 " objects");
    const Models md = models(scene, 16, 100 + trial, 1e-3);
    for (const StabilityModel* model : {static_cast<const StabilityModel*>(&md.edges),
                                        static_cast<const StabilityModel*>(&md.equilibrium)}) {
      SCOPED_TRACE(model->name());
      for (int hands : {1, 2}) {
        RemovalPlannerOptions options;
        options.hands = hands;
        const RemovalPlan plan = planRemoval(*model, RemovalTask::clear(), options);
        SCOPED_TRACE(describe(plan));
        if (hands == 2) {
          EXPECT_TRUE(plan.complete);
        }
        expectVerified(plan, md.samples);
        const int target = scene.objects[trial % scene.objects.size()].id;
        const RemovalPlan get = planRemoval(*model, RemovalTask::retrieve(target), options);
        expectVerified(get, md.samples);
      }
    }
  }
}

TEST(RemovalPlannerTest, BadInput) {
  const Fig5 f = fig5();
  const Models md = models(f.scene, 4);
  EXPECT_THROW(planRemoval(md.equilibrium, RemovalTask::retrieve(42)), InputError);
  EXPECT_THROW(planRemoval(md.equilibrium, RemovalTask::retrieve(kTableId)), InputError);
  EXPECT_THROW(EquilibriumModel{std::vector<Scene>{}}, InputError);
  Scene empty = f.scene;
  empty.objects.clear();
  EXPECT_THROW(EquilibriumModel{std::vector<Scene>{empty}}, InputError);
  std::vector<Scene> mismatched = {f.scene, f.scene};
  mismatched[1].objects.pop_back();
  EXPECT_THROW(EquilibriumModel{mismatched}, InputError);
}

}  // namespace
}  // namespace cairn::reasoning
