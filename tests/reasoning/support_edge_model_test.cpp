// The removal planner's support-edge model read from a support graph: which samples count as
// failed. A sample without edges is failed only in a graph that reports failures; a lone object
// that nothing holds up has empty samples that are analysed (the planner must see it move).
#include "cairn/reasoning/support_edge_model.h"

#include <gtest/gtest.h>

#include "cairn/core/error.h"
#include "cairn/reasoning/support_graph.h"

namespace cairn::reasoning {
namespace {

// One object (id 4) in three samples: held by the table in the first only.
SupportGraph loneObject(int failed_samples) {
  SupportGraph g;
  g.probabilistic = true;
  g.samples = 3;
  g.objects = {4};
  g.edges = {{kTableId, 4, 1.0 / 3, 1}};
  g.setSampleEdges({{{kTableId, 4}}, {}, {}});
  g.failed_samples = failed_samples;
  return g;
}

TEST(SupportEdgeModelOf, EmptySamplesOfAGraphWithoutFailuresAreAnalysed) {
  const SupportEdgeModel model = supportEdgeModelOf(loneObject(0));
  ASSERT_EQ(model.sampleCount(), 3);
  EXPECT_TRUE(model.samples()[0].not_motionless.empty());
  EXPECT_EQ(model.samples()[1].not_motionless, std::vector<int>{4});
  EXPECT_EQ(model.samples()[2].not_motionless, std::vector<int>{4});
}

TEST(SupportEdgeModelOf, EmptySamplesOfAGraphWithFailuresAreLeftOut) {
  EXPECT_EQ(supportEdgeModelOf(loneObject(2)).sampleCount(), 1);
}

TEST(SupportEdgeModelOf, EveryObjectUnsupportedInEverySampleIsNotAnError) {
  SupportGraph g;
  g.probabilistic = true;
  g.samples = 2;
  g.objects = {4};
  g.setSampleEdges({{}, {}});
  const SupportEdgeModel model = supportEdgeModelOf(g);
  EXPECT_EQ(model.sampleCount(), 2);
  g.failed_samples = 2;
  try {
    supportEdgeModelOf(g);
    FAIL() << "every sample failed, yet a model was made";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("every sample failed"), std::string::npos);
  }
}

}  // namespace
}  // namespace cairn::reasoning
