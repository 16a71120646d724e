#pragma once
// Re-perception tests: a reused probabilistic scene must give the support graph and the removal
// plan of a fresh perception of the same cloud.

#include <gtest/gtest.h>

#include <cmath>

#include "cairn/pipeline/pipeline.h"

namespace cairn::testing {

/// Expects the graph of `reused` to match that of a fresh fit of `cloud` (every edge's probability
/// within 4 standard errors of a difference of two estimates at stages.graph.samples and
/// p = 1/2), and their clearing plans to take the same steps with the same braces.
inline void expectFreshPerceptionResults(const perception::ProbabilisticScene& reused,
                                         const perception::PointCloudScene& cloud,
                                         const pipeline::PipelineOptions& stages) {
  const reasoning::SupportGraph g_reused = pipeline::graph(reused, stages);
  const reasoning::SupportGraph g_fresh = pipeline::graph(pipeline::fit(cloud, stages), stages);
  const double bound = 4.0 * std::sqrt(2.0 * 0.25 / stages.graph.samples);
  for (const reasoning::SupportGraph* g : {&g_reused, &g_fresh}) {
    for (const reasoning::SupportGraphEdge& e : g->edges) {
      EXPECT_LE(std::abs(g_reused.probability(e.supporter, e.supported) -
                         g_fresh.probability(e.supporter, e.supported)),
                bound)
          << e.supporter << " -> " << e.supported;
    }
  }
  const reasoning::RemovalPlan p_reused =
      pipeline::plan(g_reused, reasoning::RemovalTask::clear(), stages);
  const reasoning::RemovalPlan p_fresh =
      pipeline::plan(g_fresh, reasoning::RemovalTask::clear(), stages);
  ASSERT_EQ(p_reused.steps.size(), p_fresh.steps.size());
  for (std::size_t k = 0; k < p_fresh.steps.size(); ++k) {
    EXPECT_EQ(p_reused.steps[k].remove, p_fresh.steps[k].remove);
    EXPECT_EQ(p_reused.steps[k].brace, p_fresh.steps[k].brace);
  }
}

}  // namespace cairn::testing
