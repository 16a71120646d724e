// The modified RANSAC on degenerate objects (issue: bad input): a flat patch whose every
// minimal sample is coplanar and exact duplicates of one point give a valid distribution or an
// unfit object with the reason, never a crash or a non-finite state.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "cairn/core/random.h"
#include "cairn/perception/primitive_fitter.h"

namespace cairn::perception {
namespace {

TEST(PrimitiveFitter, CoplanarAndDuplicatePointsAreHandled) {
  Table table;
  table.normal = Eigen::Vector3d(0, -1, 0);
  table.offset = 0.3;
  ObjectPoints patch;
  patch.id = 4;
  Rng points_rng(3);
  std::uniform_real_distribution<float> u(-0.05f, 0.05f);
  for (int i = 0; i < 400; ++i) patch.points.emplace_back(u(points_rng), 0.2f, 1.0f + u(points_rng));
  ObjectPoints same;
  same.id = 5;
  same.points.assign(300, Eigen::Vector3f(0.0f, 0.2f, 1.0f));
  FitterOptions options;
  options.iterations = 60;
  for (const ObjectPoints* o : {&patch, &same}) {
    SCOPED_TRACE("object " + std::to_string(o->id));
    Rng rng(1);
    const ObjectDistribution d = fitObject(*o, table, Eigen::Vector3d(0, 9.81, 0), options, rng);
    EXPECT_EQ(d.id, o->id);
    if (!d.fit) {
      EXPECT_FALSE(d.problem.empty());
      continue;
    }
    for (int t = 0; t < kPrimitiveTypeCount; ++t) {
      const auto& g = d.distribution.gaussian(static_cast<PrimitiveType>(t));
      if (!g) continue;
      EXPECT_TRUE(g->mean.allFinite());
      EXPECT_TRUE(g->covariance.allFinite());
    }
    EXPECT_GT(d.distribution.mostLikely().volume(), 0.0);
  }
  Rng rng(1);
  EXPECT_FALSE(fitObject(same, table, Eigen::Vector3d(0, 9.81, 0), options, rng).fit)
      << "300 copies of one point cannot give a minimal sample";
}

}  // namespace
}  // namespace cairn::perception
