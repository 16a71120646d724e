#include "cairn/reasoning/equilibrium_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

#include "cairn/core/error.h"
#include "cairn/reasoning/contact_detector.h"
#include "scene_builders.h"

namespace cairn::reasoning {
namespace {

using Eigen::Vector3d;
using testing::addObject;
using testing::makeBox;
using testing::tableScene;

EquilibriumResult check(const Scene& s, const EquilibriumOptions& o = {},
                        const EquilibriumQuery& q = {}) {
  return checkEquilibrium(s, findContacts(s), o, q);
}

TEST(EquilibriumCheck, BoxOnTableIsMotionless) {
  Scene s = tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.05}, {0.1, 0.2, 0.1}));
  for (const auto& f : testing::testFrames()) {
    SCOPED_TRACE(f.name);
    const auto r = check(testing::transformScene(s, f.X));
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_TRUE(r.motionless(2));
    EXPECT_LT(r.find(2)->residual, 1e-6);
    EXPECT_TRUE(r.find(2)->grounded);
  }
}

TEST(EquilibriumCheck, OverhangingBoxTips) {
  // A box whose centre lies 2 cm beyond its support's edge.
  Scene s = tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.05}, {0.1, 0.1, 0.1}));
  addObject(&s, 3, makeBox({0.07, 0, 0.11}, {0.1, 0.1, 0.02}));
  const auto r = check(s);
  EXPECT_TRUE(r.motionless(2));
  EXPECT_FALSE(r.motionless(3));
  EXPECT_GT(r.find(3)->residual, 1e-2);
  // Centre just inside the edge: motionless.
  s.objects[1].primitive = makeBox({0.045, 0, 0.11}, {0.1, 0.1, 0.02});
  EXPECT_TRUE(check(s).motionless(3));
}

TEST(EquilibriumCheck, FrictionDecidesOnAnIncline) {
  // A braced (fixed) ramp tilted by 20 degrees; tan(20°) = 0.36.
  const double a = 20.0 * M_PI / 180.0;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(a, Vector3d::UnitY()));
  Scene s = tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.3}, {0.6, 0.3, 0.05}, q));
  const Vector3d n = q * Vector3d::UnitZ();
  addObject(&s, 3, makeBox(Vector3d(0, 0, 0.3) + (0.025 + 0.04) * n, {0.08, 0.08, 0.08}, q));
  EquilibriumQuery braced;
  braced.fixed = {2};
  EquilibriumOptions grippy;
  grippy.friction = 0.6;
  EquilibriumOptions slippery;
  slippery.friction = 0.2;
  for (const auto& f : testing::testFrames()) {
    SCOPED_TRACE(f.name);
    const Scene t = testing::transformScene(s, f.X);
    EXPECT_TRUE(check(t, grippy, braced).motionless(3));
    EXPECT_FALSE(check(t, slippery, braced).motionless(3));
    EXPECT_TRUE(check(t, grippy, braced).find(2)->motionless);  // fixed counts as motionless
  }
}

TEST(EquilibriumCheck, RemovalAndUngroundedComponents) {
  Scene s = tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.05}, {0.2, 0.2, 0.1}));
  addObject(&s, 3, makeBox({0, 0, 0.15}, {0.1, 0.1, 0.1}));
  const auto contacts = findContacts(s);
  EquilibriumCheck eq(s, contacts);
  EXPECT_TRUE(eq.check().motionless(3));
  EquilibriumQuery without2;
  without2.removed = {2};
  const auto r = eq.check(without2);
  EXPECT_FALSE(r.find(2)->evaluated);
  EXPECT_FALSE(r.motionless(3));
  EXPECT_FALSE(r.find(3)->grounded);
  EXPECT_EQ(r.lp_solved, 0);  // an ungrounded component needs no LP
  EquilibriumQuery without_table;
  without_table.removed = {kTableId};
  EXPECT_FALSE(eq.check(without_table).motionless(2));
  EXPECT_FALSE(eq.check(without_table).motionless(3));
  EquilibriumQuery braced;
  braced.removed = {kTableId};
  braced.fixed = {2};
  EXPECT_TRUE(eq.check(braced).motionless(3));
  EquilibriumQuery only;
  only.only = {3};
  const auto o = eq.check(only);
  EXPECT_TRUE(o.motionless(3));
  EXPECT_TRUE(o.find(2)->evaluated);  // same component
}

TEST(EquilibriumCheck, ResidualIsRelativeToTheWeight) {
  // The same tipping configuration at two densities gives the same relative residual.
  Scene s = tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.05}, {0.1, 0.1, 0.1}));
  addObject(&s, 3, makeBox({0.08, 0, 0.11}, {0.1, 0.1, 0.02}));
  EquilibriumOptions light, heavy;
  light.density = 10.0;
  heavy.density = 5000.0;
  const double r1 = check(s, light).find(3)->residual;
  const double r2 = check(s, heavy).find(3)->residual;
  EXPECT_GT(r1, 1e-2);
  EXPECT_NEAR(r1, r2, 1e-6 * r1 + 1e-9);
}

// A scene sequence like the Monte Carlo samples: the same objects with jittered poses and sizes.
// Bases reused from earlier LPs (reuse_bases) must decide exactly as CLP does from scratch, for
// the full scene and every removal, with single- and multi-object components.
TEST(EquilibriumCheck, ReusedBasesDecideAsColdLps) {
  std::mt19937 rng(7);
  std::normal_distribution<double> jitter(0.0, 0.002);
  auto j3 = [&] { return Vector3d(jitter(rng), jitter(rng), jitter(rng)); };
  EquilibriumOptions cold, warm;
  cold.reuse_bases = false;
  warm.reuse_bases = true;
  int lps = 0, certified = 0, multi = 0, falls = 0;
  for (int sample = 0; sample < 60; ++sample) {
    SCOPED_TRACE(sample);
    Scene s = tableScene();
    // A base, a board overhanging it (held by a box on its supported end), a box leaning
    // against the base's side and a small box on the board's free end.
    addObject(&s, 2, makeBox(Vector3d(0, 0, 0.05) + j3(), Vector3d(0.1, 0.1, 0.1) + j3()));
    addObject(&s, 3, makeBox(Vector3d(0.06, 0, 0.11) + j3(), Vector3d(0.2, 0.08, 0.02)));
    addObject(&s, 4, makeBox(Vector3d(-0.02, 0, 0.15) + j3(), Vector3d(0.06, 0.06, 0.06)));
    addObject(&s, 5, makeBox(Vector3d(0.1 + jitter(rng), 0, 0.03), Vector3d(0.1, 0.1, 0.06)));
    addObject(&s, 6, makeBox(Vector3d(0.13, 0, 0.14) + j3(), Vector3d(0.04, 0.04, 0.04)));
    const auto contacts = findContacts(s);
    const EquilibriumCheck a(s, contacts, cold), b(s, contacts, warm);
    std::vector<EquilibriumQuery> queries(1);
    for (int id = 2; id <= 6; ++id) {
      EquilibriumQuery q;
      q.removed = {id};
      queries.push_back(q);
      q.only = {id == 6 ? 3 : id + 1};
      q.neighborhood = 0;
      queries.push_back(q);
    }
    for (const auto& q : queries) {
      const auto ra = a.check(q), rb = b.check(q);
      ASSERT_TRUE(ra.ok() && rb.ok());
      EXPECT_EQ(ra.lp_certified, 0);
      EXPECT_EQ(ra.lp_solved, rb.lp_solved);
      lps += rb.lp_solved;
      certified += rb.lp_certified;
      for (size_t i = 0; i < ra.objects.size(); ++i) {
        const auto &oa = ra.objects[i], &ob = rb.objects[i];
        EXPECT_EQ(oa.evaluated, ob.evaluated) << oa.id;
        EXPECT_EQ(oa.motionless, ob.motionless) << oa.id;
        EXPECT_EQ(oa.component, ob.component) << oa.id;
        if (oa.evaluated && !oa.motionless) {
          ++falls;
          // Not motionless: the certified residual is above the tolerance too.
          EXPECT_GT(ob.residual, warm.tolerance);
        }
        if (oa.evaluated && oa.component != static_cast<int>(i)) ++multi;
      }
    }
  }
  // The sequence exercises the certificates (most LPs) and both outcomes.
  EXPECT_GT(certified, lps / 2);
  EXPECT_GT(multi, 0);
  EXPECT_GT(falls, 0);
}

TEST(EquilibriumCheck, NoReuseWithAnIterationLimit) {
  Scene s = tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.05}, {0.1, 0.1, 0.1}));
  EquilibriumOptions o;
  o.max_iterations = 1000;
  for (int i = 0; i < 3; ++i) {
    const auto r = check(s, o);
    EXPECT_TRUE(r.motionless(2));
    EXPECT_EQ(r.lp_certified, 0);
  }
  EquilibriumOptions reuse;
  check(s, reuse);
  EXPECT_EQ(check(s, reuse).lp_certified, 1);  // the same LP again: its own basis decides
}

// A cache given in the options serves every check that holds it, on any thread; without one,
// each thread keeps its own.
TEST(EquilibriumCheck, SharedBasisCacheServesOtherThreads) {
  Scene s = tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.05}, {0.1, 0.1, 0.1}));
  addObject(&s, 3, makeBox({0.01, 0, 0.13}, {0.1, 0.1, 0.06}));  // stacked
  const auto contacts = findContacts(s);
  auto onNewThread = [&](const EquilibriumOptions& o) {
    EquilibriumResult r;
    std::thread([&] { r = EquilibriumCheck(s, contacts, o).check(); }).join();
    return r;
  };
  EquilibriumOptions shared;
  shared.basis_cache = makeLpBasisCache();
  const EquilibriumResult first = onNewThread(shared), second = onNewThread(shared);
  EXPECT_EQ(first.lp_certified, 0);
  EXPECT_EQ(second.lp_certified, second.lp_solved);  // the first thread's bases decide
  EXPECT_GT(second.lp_solved, 0);
  const EquilibriumResult own1 = onNewThread({}), own2 = onNewThread({});
  EXPECT_EQ(own1.lp_certified, 0);
  EXPECT_EQ(own2.lp_certified, 0);  // a new thread: an empty cache of its own
  for (const EquilibriumResult* r : {&first, &second, &own1, &own2}) {
    EXPECT_TRUE(r->motionless(2) && r->motionless(3));
  }
}

// The LP of one object keeps its basis under the object too: an LP of the same object with
// other contacts (here a neighbour fixed instead of removed) is decided by it without CLP.
TEST(EquilibriumCheck, OneObjectsBasisDecidesItsLpsWithOtherContacts) {
  Scene s = tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.05}, {0.1, 0.1, 0.1}));
  addObject(&s, 3, makeBox({0.1, 0, 0.05}, {0.1, 0.1, 0.1}));  // side by side, touching
  const auto contacts = findContacts(s);
  EquilibriumOptions o;
  o.basis_cache = makeLpBasisCache();
  EquilibriumResult without, braced;
  std::thread([&] {  // a fresh thread: nothing kept from other tests
    const EquilibriumCheck check(s, contacts, o);
    EquilibriumQuery removed, fixed;
    removed.removed = {3};
    removed.only = {2};
    fixed.fixed = {3};
    fixed.only = {2};
    without = check.check(removed);
    braced = check.check(fixed);
  }).join();
  EXPECT_TRUE(without.motionless(2));
  EXPECT_TRUE(braced.motionless(2));
  EXPECT_EQ(without.lp_solved, 1);
  EXPECT_EQ(without.lp_certified, 0);  // CLP
  EXPECT_EQ(braced.lp_solved, 1);
  EXPECT_EQ(braced.lp_certified, 1);  // another key: the object's basis decides
}

TEST(EquilibriumCheck, InvalidInput) {
  Scene s = tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.05}, {0.1, 0.1, 0.1}));
  EquilibriumOptions bad;
  bad.cone_edges = 3;
  EXPECT_FALSE(bad.isValid(nullptr));
  EXPECT_THROW(check(s, bad), InputError);
  s.gravity = Vector3d::Zero();
  EXPECT_THROW(check(s), InputError);
}

}  // namespace
}  // namespace cairn::reasoning
