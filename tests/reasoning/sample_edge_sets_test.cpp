// SampleEdgeSets: building, the checks of assign() (a received sample's flat arrays) and the
// SupportGraph helpers that map (supporter, supported) pairs onto the edge list.
#include "cairn/reasoning/sample_edge_sets.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "cairn/core/error.h"
#include "cairn/core/scene.h"
#include "cairn/reasoning/support_graph.h"

namespace cairn::reasoning {
namespace {

using Indices = std::vector<std::uint32_t>;

void expectInputError(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected '" << needle << "')";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(SampleEdgeSets, AppendsSamplesFlat) {
  SampleEdgeSets s;
  EXPECT_TRUE(s.empty());
  EXPECT_EQ(s.size(), 0u);
  const Indices a{0, 2, 5}, none{}, b{1};
  s.append(a.data(), a.data() + a.size());
  s.append(none.data(), none.data());
  s.append(b.data(), b.data() + b.size());
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s.entries(), 4u);
  EXPECT_EQ(Indices(s[0].begin(), s[0].end()), a);
  EXPECT_TRUE(s[1].empty());
  EXPECT_EQ(s[2][0], 1u);
  EXPECT_EQ(s.offsets(), (Indices{0, 3, 3, 4}));
  EXPECT_EQ(s.edgeBound(), 6u);
  const Indices unsorted{3, 1};
  EXPECT_THROW(s.append(unsorted.data(), unsorted.data() + 2), std::logic_error);
  s.clear();
  EXPECT_TRUE(s.empty());
  EXPECT_EQ(s.edgeBound(), 0u);
}

// A table of flat arrays: accepted ones (an unsorted sample is sorted) and rejected ones with
// the problem named.
TEST(SampleEdgeSets, AssignChecksReceivedArrays) {
  SampleEdgeSets s;
  s.assign({0, 2, 2, 3}, {0, 1, 2}, 3, 3);
  EXPECT_EQ(s.size(), 3u);
  EXPECT_EQ(s.edgeBound(), 3u);
  s.assign({0, 3}, {2, 0, 1}, 1, 3);
  EXPECT_EQ(s.indices(), (Indices{0, 1, 2}));
  s.assign({}, {}, 5, 3);
  EXPECT_TRUE(s.empty());

  struct Bad {
    Indices offsets, indices;
    std::size_t samples, edges;
    const char* needle;
  };
  const Bad bad[] = {
      {{}, {0}, 0, 3, "without offsets"},
      {{0, 1}, {0}, 2, 3, "samples + 1"},
      {{1, 1}, {0}, 1, 3, "from 0 to the index count"},
      {{0, 1}, {0, 1}, 1, 3, "from 0 to the index count"},
      {{0, 2, 1, 2}, {0, 1}, 3, 3, "decreasing at sample 1"},
      {{0, 1, 2}, {0, 3}, 2, 3, "sample 1: edge index 3 outside the edge list"},
      {{0, 2}, {0, 0x80000000u}, 1, 3, "edge index 2147483648 outside the edge list"},
      {{0, 3}, {1, 0, 1}, 1, 3, "sample 0: an edge repeats"},
      {{0, 2}, {1, 1}, 1, 3, "an edge repeats"},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.needle);
    s.assign({0, 1}, {0}, 1, 1);
    expectInputError([&] { s.assign(b.offsets, b.indices, b.samples, b.edges); }, b.needle);
    EXPECT_TRUE(s.empty());
  }
}

TEST(SampleEdgeSets, SupportGraphMapsPairsOntoItsEdges) {
  SupportGraph g;
  g.samples = 3;
  g.edges = {{kTableId, 2, 1.0, 3}, {kTableId, 3, 2.0 / 3, 2}, {2, 3, 1.0 / 3, 1}};
  g.setSampleEdges({{{kTableId, 3}, {kTableId, 2}}, {{2, 3}, {kTableId, 2}}, {}});
  ASSERT_EQ(g.sample_edges.size(), 3u);
  EXPECT_EQ(g.sample_edges.indices(), (Indices{0, 1, 0, 2}));
  EXPECT_EQ(g.sampleEdgePairs(1), (std::vector<std::pair<int, int>>{{kTableId, 2}, {2, 3}}));
  EXPECT_TRUE(g.sampleEdgePairs(2).empty());
  expectInputError([&] { g.setSampleEdges({{{3, 2}}}); }, "not among the graph's edges");
  expectInputError([&] { g.setSampleEdges({{{2, 3}, {2, 3}}}); }, "repeats");
}

}  // namespace
}  // namespace cairn::reasoning
