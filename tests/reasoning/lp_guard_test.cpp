// The equilibrium LPs never hand CLP an input it aborts on (reasoning/src/lp_start_guard.h):
// contacts whose points nearly coincide after LPs of well-spread contacts (a kept basis maps
// onto near-duplicate columns, a numerically singular start: CLP asserted in its primal
// simplex), and non-finite contact points.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "cairn/core/error.h"
#include "cairn/reasoning/equilibrium_check.h"
#include "scene_builders.h"

namespace cairn::reasoning {
namespace {

using Eigen::Vector3d;

struct Check {
  Scene scene;
  Contact contact;
};

// The checks of one seed of the generator that found the abort: a box on the table, first
// with a contact at four spread points, then five contacts whose 2-7 points lie within
// 1e-15 .. 1e-5 (relative to the box) of one point, some with a slightly tilted normal.
std::vector<Check> clusteredContacts(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  auto logu = [&](double lo, double hi) {
    return std::exp(std::log(lo) + u(rng) * (std::log(hi) - std::log(lo)));
  };
  Scene s = testing::tableScene();
  const double h = logu(1e-3, 0.3);
  const double sx = logu(1e-3, 0.5);
  const double sy = logu(1e-3, 0.5);
  const Vector3d size(sx, sy, h);
  testing::addObject(&s, 2, testing::makeBox(Vector3d(0, 0, h / 2), size));
  std::vector<Check> out;
  for (int round = 0; round < 6; ++round) {
    Contact k;
    k.body_a = kTableId;
    k.body_b = 2;
    const double off = round == 0 ? 1.0 : logu(1e-15, 1e-5);
    const double scale = logu(1e-6, 1);
    const double cx = scale * (u(rng) - 0.5) * size.x();
    const double cy = (u(rng) - 0.5) * size.y() * (round == 0 ? 0 : 1);
    const int np = round == 0 ? 4 : 2 + static_cast<int>(rng() % 6);
    for (int p = 0; p < np; ++p) {
      const double turn = round ? u(rng) : 0.0;
      const double ang = 6.2831853 * p / np + turn;
      k.points.push_back(round == 0 ? Vector3d(std::cos(ang) * size.x() / 2,
                                               std::sin(ang) * size.y() / 2, 0)
                                    : Vector3d(cx + off * std::cos(ang) * size.x(),
                                               cy + off * std::sin(ang) * size.y(), 0));
    }
    if (rng() % 2) {
      k.normal = Vector3d::UnitZ();
    } else {
      const double tilt = logu(1e-12, 1e-2);
      k.normal = Vector3d(tilt, 0, 1).normalized();
    }
    out.push_back({s, k});
  }
  return out;
}

// The results of the checks, in order, on a thread of their own (so that the bases this
// thread keeps are those of these checks only, as in the process that aborted).
std::vector<EquilibriumResult> runOnFreshThread(const std::vector<Check>& checks,
                                                bool reuse_bases) {
  std::vector<EquilibriumResult> results;
  std::thread([&] {
    EquilibriumOptions o;
    o.reuse_bases = reuse_bases;
    for (const Check& c : checks) results.push_back(checkEquilibrium(c.scene, {c.contact}, o));
  }).join();
  return results;
}

TEST(LpStartGuard, ClusteredContactPointsAfterSpreadOnes) {
  // Seed 12616, the first of this generator's seeds to abort in CLP before the guard (alone,
  // on a fresh thread, too): `alpha < 0` (ClpNonLinearCost.hpp:256, in the primal simplex
  // that CLP's dual falls back to); its later LPs started from the first LP's basis mapped
  // onto near-duplicate columns (docs/fuzzing.md, "CLP").
  const std::vector<Check> checks = clusteredContacts(12616);
  ASSERT_EQ(checks.size(), 6u);
  const auto reused = runOnFreshThread(checks, true);
  const auto fresh = runOnFreshThread(checks, false);  // CLP from its slack basis, every LP
  ASSERT_EQ(reused.size(), checks.size());
  for (size_t i = 0; i < checks.size(); ++i) {
    SCOPED_TRACE("check " + std::to_string(i));
    ASSERT_TRUE(reused[i].ok()) << reused[i].message;
    ASSERT_TRUE(fresh[i].ok()) << fresh[i].message;
    // One object: its residual is the LP's optimum, the same from any start.
    EXPECT_EQ(reused[i].motionless(2), fresh[i].motionless(2));
    EXPECT_NEAR(reused[i].find(2)->residual, fresh[i].find(2)->residual, 1e-5);
  }
}

TEST(LpStartGuard, NonFiniteContactPointIsRefused) {
  Scene s = testing::tableScene();
  testing::addObject(&s, 2, testing::makeBox({0, 0, 0.05}, {0.1, 0.1, 0.1}));
  Contact c;
  c.body_a = kTableId;
  c.body_b = 2;
  c.points = {{-0.05, -0.05, 0}, {0.05, std::nan(""), 0}, {0.05, 0.05, 0}};
  try {
    checkEquilibrium(s, {c});
    FAIL() << "a NaN contact point was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contact 1-2 has a point that is not finite"),
              std::string::npos)
        << e.what();
  }
  c.points[1] = {0.05, -0.05, INFINITY};
  EXPECT_THROW(checkEquilibrium(s, {c}), InputError);
  c.points[1] = {0.05, -0.05, 0};
  EXPECT_TRUE(checkEquilibrium(s, {c}).motionless(2));
}

}  // namespace
}  // namespace cairn::reasoning
