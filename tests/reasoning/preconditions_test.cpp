// The reasoning headers' preconditions: checked ones throw std::logic_error (a programming error,
// cairn/core/precondition.h), and the stability views accept any masks as their headers say.
#include <gtest/gtest.h>

#include <stdexcept>

#include "cairn/reasoning/support_edge_model.h"
#include "cairn/reasoning/support_graph.h"

namespace cairn::reasoning {
namespace {

TEST(Preconditions, SampleEdgePairsChecksTheSampleIndexAndTheEdgeList) {
  SupportGraph g;
  g.samples = 2;
  g.edges = {{kTableId, 2, 1.0, 2}, {2, 3, 0.5, 1}};
  g.setSampleEdges({{{kTableId, 2}, {2, 3}}, {{kTableId, 2}}});
  EXPECT_EQ(g.sampleEdgePairs(0).size(), 2u);
  EXPECT_THROW(g.sampleEdgePairs(2), std::logic_error);
  g.edges.pop_back();  // the sets now index past the edge list
  EXPECT_THROW(g.sampleEdgePairs(1), std::logic_error);
}

// Objects 2, 3, 4 (indices 0, 1, 2): 3 stands on 2 in every sample, 4 alone on the table and
// not motionless in the second sample.
SupportEdgeModel model() {
  SampleSupport a;
  a.edges = {{kTableId, 2}, {2, 3}, {kTableId, 4}};
  SampleSupport b = a;
  b.not_motionless = {4};
  return SupportEdgeModel({2, 3, 4}, {a, b});
}

TEST(Preconditions, ViewRequiresAGroupClosedUnderInteractions) {
  const SupportEdgeModel m = model();
  EXPECT_TRUE(m.isClosedGroup(objectBit(0) | objectBit(1)));
  EXPECT_TRUE(m.isClosedGroup(objectBit(2)));
  EXPECT_TRUE(m.isClosedGroup(0));
  EXPECT_TRUE(m.isClosedGroup(m.allObjects() | objectBit(40)));  // bits past the objects ignored
  EXPECT_FALSE(m.isClosedGroup(objectBit(0)));  // 3 rests on 2: they interact
  EXPECT_FALSE(m.isClosedGroup(objectBit(1) | objectBit(2)));
  EXPECT_THROW(m.view(objectBit(0)), std::logic_error);
  EXPECT_NO_THROW(m.view(objectBit(2)));
  EXPECT_NO_THROW(m.view(0));
}

TEST(Preconditions, UnstableIgnoresBitsOutsideTheGroupAndFixedObjectsNotPresent) {
  const SupportEdgeModel m = model();
  const ObjectMask group = objectBit(0) | objectBit(1);
  auto view = m.view(group);
  // Taking 2 away makes 3 fall in both samples.
  const InstabilityMap expected = view->unstable(objectBit(1), 0);
  EXPECT_EQ(expected.objects, objectBit(1));
  const InstabilityMap with_outside =
      view->unstable(objectBit(1) | objectBit(2), objectBit(0) | objectBit(2));
  EXPECT_EQ(with_outside.objects, expected.objects);
  EXPECT_EQ(with_outside.rows, expected.rows);
}

}  // namespace
}  // namespace cairn::reasoning
