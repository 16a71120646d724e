// EquilibriumOptions::verdicts_only: components of several objects bounded object by object
// (single-object relaxations) get the verdicts of the cold LPs.
#include <gtest/gtest.h>

#include <random>

#include "cairn/reasoning/contact_detector.h"
#include "cairn/reasoning/equilibrium_check.h"
#include "scene_builders.h"

namespace cairn::reasoning {
namespace {

using Eigen::Vector3d;
using testing::addObject;
using testing::makeBox;
using testing::tableScene;

TEST(EquilibriumRelaxation, VerdictsOnlyDecidesAsColdLps) {
  std::mt19937 rng(11);
  std::normal_distribution<double> jitter(0.0, 0.0005);
  auto j3 = [&] { return Vector3d(jitter(rng), jitter(rng), jitter(rng)); };
  EquilibriumOptions cold, verdicts;
  cold.reuse_bases = false;
  verdicts.verdicts_only = true;
  int bounded = 0, motionless = 0, falls = 0;
  for (int sample = 0; sample < 30; ++sample) {
    SCOPED_TRACE(sample);
    Scene s = tableScene();
    // A board (2, held fixed) with two boxes side by side pressed against its underside (3, 4;
    // neither is held by the other nor by the board: a component of two falling objects
    // whose relaxations fall too), and a stack of two boxes on the table (5, 6: motionless,
    // the relaxations do not decide them).
    addObject(&s, 2, makeBox(Vector3d(0, 0, 0.3), Vector3d(0.3, 0.3, 0.02)));
    addObject(&s, 3, makeBox(Vector3d(0, 0, 0.24) + j3(), Vector3d(0.1, 0.1, 0.1)));
    addObject(&s, 4, makeBox(Vector3d(0.1, 0, 0.24) + j3(), Vector3d(0.1, 0.1, 0.1)));
    addObject(&s, 5, makeBox(Vector3d(0.5, 0, 0.05) + j3(), Vector3d(0.1, 0.1, 0.1)));
    addObject(&s, 6, makeBox(Vector3d(0.5, 0, 0.13) + j3(), Vector3d(0.06, 0.06, 0.06)));
    const auto contacts = findContacts(s);
    const EquilibriumCheck a(s, contacts, cold), b(s, contacts, verdicts);
    std::vector<EquilibriumQuery> queries(1);
    queries[0].fixed = {2};
    for (int id = 3; id <= 6; ++id) {
      EquilibriumQuery q;
      q.fixed = {2};
      q.removed = {id};
      queries.push_back(q);
    }
    for (const auto& q : queries) {
      const auto ra = a.check(q), rb = b.check(q);
      ASSERT_TRUE(ra.ok() && rb.ok()) << ra.message << rb.message;
      for (size_t i = 0; i < ra.objects.size(); ++i) {
        const auto &oa = ra.objects[i], &ob = rb.objects[i];
        EXPECT_EQ(oa.evaluated, ob.evaluated) << oa.id;
        EXPECT_EQ(oa.motionless, ob.motionless) << oa.id;
        EXPECT_EQ(oa.component, ob.component) << oa.id;
        if (!oa.evaluated) continue;
        if (oa.motionless) {
          ++motionless;
        } else {
          ++falls;
          EXPECT_GT(ob.residual, verdicts.tolerance);
        }
      }
      // Components decided by the relaxations leave their contact forces unset.
      for (size_t k = 0; k < contacts.size(); ++k) {
        if (ra.contact_force[k] >= 0.0 && rb.contact_force[k] < 0.0) ++bounded;
      }
    }
  }
  EXPECT_GT(bounded, 0);
  EXPECT_GT(motionless, 0);
  EXPECT_GT(falls, 0);
}

}  // namespace
}  // namespace cairn::reasoning
