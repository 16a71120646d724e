#include "cairn/dds/graph_conversion.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "cairn/core/error.h"
#include "cairn/dds/scene_conversion.h"
#include "require.h"

namespace cairn::dds {
namespace {

using detail::require;

// An edge's (supporter, supported) key and its index in the message's edge list, sorted by key
// for binary search (toMsg looks up every sample's every edge: 12 800 look-ups for 64 objects
// with m = 200).
using EdgeIndex = std::vector<std::pair<std::pair<int, int>, std::uint32_t>>;

bool sortedContains(const std::vector<int>& ids, int id) {
  return std::binary_search(ids.begin(), ids.end(), id);
}

}  // namespace

cairn_msgs::msg::SupportGraph toMsg(const SupportGraph& graph, const MessageHeader& header) {
  cairn_msgs::msg::SupportGraph msg;
  msg.header(toMsg(header));
  setSceneFields(graph.scene, &msg);
  msg.object_ids({graph.objects.begin(), graph.objects.end()});
  msg.probabilistic(graph.probabilistic);
  msg.method(toString(graph.method));
  msg.samples(static_cast<std::uint32_t>(std::max(graph.samples, 0)));
  msg.seed(graph.seed);
  msg.failed_samples(static_cast<std::uint32_t>(std::max(graph.failed_samples, 0)));
  msg.lp_failures(static_cast<std::uint32_t>(std::max(graph.lp_failures, 0)));
  EdgeIndex index;
  index.reserve(graph.edges.size());
  msg.edges().reserve(graph.edges.size());
  for (const SupportGraphEdge& e : graph.edges) {
    cairn_msgs::msg::SupportEdge m;
    m.supporter(e.supporter);
    m.supported(e.supported);
    m.probability(e.probability);
    m.count(static_cast<std::uint32_t>(std::max(e.count, 0)));
    index.emplace_back(std::make_pair(e.supporter, e.supported),
                       static_cast<std::uint32_t>(msg.edges().size()));
    msg.edges().push_back(std::move(m));
  }
  // Keys repeat only in an inconsistent graph; the first index wins, as with the map before.
  std::stable_sort(index.begin(), index.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  // A sample's edges are sorted, so its next edge is usually the entry after the previous
  // one's: try that first, then search the rest.
  auto hint = index.begin();
  const auto find = [&index, &hint](const std::pair<int, int>& key) {
    if (hint == index.end() || !(hint->first == key)) {
      hint = std::lower_bound(index.begin(), index.end(), key,
                              [](const auto& entry, const auto& k) { return entry.first < k; });
      if (hint == index.end() || !(hint->first == key)) return index.end();
    }
    return hint++;
  };
  if (!graph.sample_edges.empty()) {
    auto& offsets = msg.sample_edge_offsets();
    auto& indices = msg.sample_edge_indices();
    offsets.reserve(graph.sample_edges.size() + 1);
    std::size_t total = 0;
    for (const auto& edges : graph.sample_edges) total += edges.size();
    indices.reserve(total);
    offsets.push_back(0);
    for (std::size_t i = 0; i < graph.sample_edges.size(); ++i) {
      hint = index.begin();
      for (const auto& e : graph.sample_edges[i]) {
        const auto it = find(e);
        require(it != index.end(), [&] {
          return "support graph: sample " + std::to_string(i) + " has the edge " +
                 std::to_string(e.first) + " -> " + std::to_string(e.second) +
                 ", which is not among the graph's edges";
        });
        indices.push_back(it->second);
      }
      offsets.push_back(static_cast<std::uint32_t>(indices.size()));
    }
  }
  msg.warnings(graph.warnings);
  return msg;
}

GraphMessage fromMsg(const cairn_msgs::msg::SupportGraph& msg, const MessageLimits& limits) {
  const std::string what = "SupportGraph: ";
  GraphMessage out;
  out.header = fromMsg(msg.header(), limits);
  SupportGraph& g = out.graph;
  g.scene = sceneFromMsg(msg, limits);
  g.scene.source = out.header.source;

  // The scene's objects are sorted by id (sceneFromMsg checks it), so these are too.
  std::vector<int> fitted;
  fitted.reserve(g.scene.objects.size());
  for (const ObjectDistribution& o : g.scene.objects) {
    if (o.fit) fitted.push_back(o.id);
  }
  throwInputErrorUnless(msg.object_ids().size() <= limits.max_objects,
                        what + "object_ids: more than the object limit");
  int previous = kTableId;
  for (int id : msg.object_ids()) {
    require(id > previous,
            [&] { return what + "object_ids: not ascending at " + std::to_string(id); });
    require(sortedContains(fitted, id), [&] {
      return what + "object_ids: unknown id " + std::to_string(id) +
             " (not a fitted object of the scene)";
    });
    previous = id;
  }
  g.objects.assign(msg.object_ids().begin(), msg.object_ids().end());
  const std::vector<int>& known = g.objects;  // ascending (checked above)

  g.probabilistic = msg.probabilistic();
  throwInputErrorUnless(msg.method().size() <= limits.max_string, what + "method: too long");
  const auto method = supportMethodFromString(msg.method());
  throwInputErrorUnless(method.has_value(),
                        what + "method: unknown '" + msg.method() + "' (steq, steq-sp)");
  g.method = *method;
  throwInputErrorUnless(msg.samples() <= limits.max_samples,
                        what + "samples: " + std::to_string(msg.samples()) +
                            ", more than the limit " + std::to_string(limits.max_samples));
  throwInputErrorUnless(msg.failed_samples() <= msg.samples() &&
                            msg.lp_failures() <= msg.samples(),
                        what + "failed_samples / lp_failures exceed samples");
  g.samples = static_cast<int>(msg.samples());
  g.seed = msg.seed();
  g.failed_samples = static_cast<int>(msg.failed_samples());
  g.lp_failures = static_cast<int>(msg.lp_failures());

  throwInputErrorUnless(msg.edges().size() <= limits.max_edges,
                        what + std::to_string(msg.edges().size()) +
                            " edges, more than the limit " + std::to_string(limits.max_edges));
  g.edges.reserve(msg.edges().size());
  std::pair<int, int> last{-1, -1};
  for (std::size_t k = 0; k < msg.edges().size(); ++k) {
    const auto& m = msg.edges()[k];
    auto field = [&](const std::string& problem) {
      return [&, problem] {
        return what + "edges[" + std::to_string(k) + "] " + std::to_string(m.supporter()) +
               " -> " + std::to_string(m.supported()) + ": " + problem;
      };
    };
    require(m.supporter() == kTableId || sortedContains(known, m.supporter()),
            [&] { return field("unknown supporter id " + std::to_string(m.supporter()))(); });
    require(sortedContains(known, m.supported()),
            [&] { return field("unknown supported id " + std::to_string(m.supported()))(); });
    require(m.supporter() != m.supported(), [&] { return field("self edge")(); });
    const std::pair<int, int> key{m.supporter(), m.supported()};
    require(k == 0 || last < key, [&] { return field("edges not sorted or repeated")(); });
    last = key;
    require(std::isfinite(m.probability()) && m.probability() >= 0.0 && m.probability() <= 1.0,
            [&] {
              return field("probability " + std::to_string(m.probability()) +
                           " is not in [0, 1]")();
            });
    require(m.count() <= msg.samples(), [&] { return field("count exceeds samples")(); });
    SupportGraphEdge e;
    e.supporter = m.supporter();
    e.supported = m.supported();
    e.probability = m.probability();
    e.count = static_cast<int>(m.count());
    g.edges.push_back(e);
  }

  const auto& offsets = msg.sample_edge_offsets();
  const auto& indices = msg.sample_edge_indices();
  if (offsets.empty()) {
    throwInputErrorUnless(indices.empty(),
                          what + "sample_edge_indices without sample_edge_offsets");
  } else {
    throwInputErrorUnless(offsets.size() == static_cast<std::size_t>(msg.samples()) + 1,
                          what + "sample_edge_offsets: " + std::to_string(offsets.size()) +
                              " offsets for " + std::to_string(msg.samples()) +
                              " samples (need samples + 1)");
    throwInputErrorUnless(offsets.front() == 0 && offsets.back() == indices.size(),
                          what + "sample_edge_offsets: must run from 0 to the index count " +
                              std::to_string(indices.size()));
    g.sample_edges.resize(msg.samples());
    for (std::size_t i = 0; i + 1 < offsets.size(); ++i) {
      require(offsets[i] <= offsets[i + 1], [&] {
        return what + "sample_edge_offsets: decreasing at sample " + std::to_string(i);
      });
      auto& edges = g.sample_edges[i];
      edges.reserve(offsets[i + 1] - offsets[i]);
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        require(indices[k] < g.edges.size(), [&] {
          return what + "sample " + std::to_string(i) + ": edge index " +
                 std::to_string(indices[k]) + " outside the edge list";
        });
        const SupportGraphEdge& e = g.edges[indices[k]];
        edges.emplace_back(e.supporter, e.supported);
      }
      // Sorted (the edge list is, so edges in index order usually are already); no repeats.
      if (!std::is_sorted(edges.begin(), edges.end())) std::sort(edges.begin(), edges.end());
      require(std::adjacent_find(edges.begin(), edges.end()) == edges.end(),
              [&] { return what + "sample " + std::to_string(i) + ": an edge repeats"; });
    }
  }

  throwInputErrorUnless(msg.warnings().size() <= limits.max_edges,
                        what + "warnings: more than the limit");
  for (const std::string& w : msg.warnings()) {
    throwInputErrorUnless(w.size() <= limits.max_string, what + "warnings: a line is too long");
  }
  g.warnings = msg.warnings();
  return out;
}

}  // namespace cairn::dds
