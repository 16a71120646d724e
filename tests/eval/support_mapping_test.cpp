// mapSupportToObjects: segment edges carried over to ground-truth objects (dropped internal and
// unmatched edges, the per-sample union of merged pairs, the fallback without samples).
#include "cairn/eval/support_mapping.h"

#include <gtest/gtest.h>

#include "cairn/core/error.h"
#include "cairn/core/scene.h"

namespace cairn::eval {
namespace {

// A probabilistic graph from per-sample edge lists (edges and probabilities derived from them).
reasoning::SupportGraph graphFromSamples(
    const std::vector<std::vector<std::pair<int, int>>>& samples, int failed = 0) {
  reasoning::SupportGraph g;
  g.samples = static_cast<int>(samples.size());
  g.failed_samples = failed;
  std::map<std::pair<int, int>, int> counts;
  for (const auto& s : samples)
    for (const auto& e : s) ++counts[e];
  const int analysed = g.samples - failed;
  for (const auto& [e, n] : counts) {
    g.edges.push_back({e.first, e.second, static_cast<double>(n) / analysed, n});
  }
  g.setSampleEdges(samples);
  return g;
}

TEST(SupportMapping, IdentityKeepsTheGraph) {
  const reasoning::SupportGraph g = graphFromSamples({{{kTableId, 2}, {2, 3}}, {{kTableId, 2}}});
  SupportMappingReport r;
  const reasoning::SupportProbabilities p = mapSupportToObjects(g, {{2, 2}, {3, 3}}, &r);
  EXPECT_EQ(p, g.probabilities());
  EXPECT_EQ(r.edges, 2);
  EXPECT_EQ(r.internal_edges, 0);
  EXPECT_EQ(r.unmatched_edges, 0);
  EXPECT_EQ(r.merged_pairs, 0);
}

TEST(SupportMapping, RenumbersDropsInternalAndUnmatchedEdges) {
  // Segments 2 and 3 are two halves of object 20; segment 4 is object 30; segment 5 matches
  // nothing (a piece of the table edge).
  const reasoning::SupportGraph g =
      graphFromSamples({{{kTableId, 2}, {2, 3}, {3, 4}, {5, 4}}, {{kTableId, 2}, {2, 3}, {5, 4}}});
  SupportMappingReport r;
  const reasoning::SupportProbabilities p = mapSupportToObjects(g, {{2, 20}, {3, 20}, {4, 30}}, &r);
  EXPECT_EQ(p, (reasoning::SupportProbabilities{{{kTableId, 20}, 1.0}, {{20, 30}, 0.5}}));
  EXPECT_EQ(r.edges, 4);
  EXPECT_EQ(r.internal_edges, 1);   // 2 -> 3
  EXPECT_EQ(r.unmatched_edges, 1);  // 5 -> 4
  EXPECT_EQ(r.merged_pairs, 0);
}

TEST(SupportMapping, MergedPairsTakeTheUnionOverSamples) {
  // Segments 2 and 3 are both object 20, each supporting object 30 (segment 4) in different
  // samples: P(20 supports 30) is the share of samples with either edge, 3 of 4, more than
  // either edge's 0.5. Both on the table in 2 samples each, together in every sample but the
  // failed one, which is left out.
  const reasoning::SupportGraph g = graphFromSamples({{{kTableId, 2}, {2, 4}},
                                                      {{kTableId, 3}, {3, 4}},
                                                      {{kTableId, 2}, {2, 4}, {3, 4}},
                                                      {{kTableId, 3}},
                                                      {}},
                                                     /*failed=*/1);
  SupportMappingReport r;
  const reasoning::SupportProbabilities p = mapSupportToObjects(g, {{2, 20}, {3, 20}, {4, 30}}, &r);
  EXPECT_DOUBLE_EQ(p.at({20, 30}), 0.75);
  EXPECT_DOUBLE_EQ(p.at({kTableId, 20}), 1.0);
  EXPECT_EQ(p.size(), 2u);
  EXPECT_EQ(r.merged_pairs, 2);

  // Without per-sample edges (a graph read without samples): the largest source probability.
  reasoning::SupportGraph no_samples = g;
  no_samples.sample_edges.clear();
  const reasoning::SupportProbabilities q =
      mapSupportToObjects(no_samples, {{2, 20}, {3, 20}, {4, 30}});
  EXPECT_DOUBLE_EQ(q.at({20, 30}), 0.5);
  EXPECT_DOUBLE_EQ(q.at({kTableId, 20}), 0.5);
}

TEST(SupportMapping, UnmatchedSupportedObjectsAndBadMaps) {
  // An object that no segment stands for simply gets no edge; a map onto the table id is a
  // caller error.
  const reasoning::SupportGraph g = graphFromSamples({{{kTableId, 2}}});
  EXPECT_TRUE(mapSupportToObjects(g, {}).empty());
  EXPECT_THROW(mapSupportToObjects(g, {{2, kTableId}}), InputError);
}

}  // namespace
}  // namespace cairn::eval
