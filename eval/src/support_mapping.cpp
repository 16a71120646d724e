#include "cairn/eval/support_mapping.h"

#include <algorithm>
#include <optional>
#include <set>
#include <utility>

#include "cairn/core/error.h"
#include "cairn/core/scene.h"

namespace cairn::eval {
namespace {

enum class Fate { kKept, kInternal, kUnmatched };

// The object pair of segment edge (a, b), or why it has none.
std::pair<Fate, std::pair<int, int>> mapEdge(const std::pair<int, int>& edge,
                                             const std::map<int, int>& segment_to_object) {
  auto object = [&](int id) -> std::optional<int> {
    if (id == kTableId) return kTableId;
    const auto it = segment_to_object.find(id);
    if (it == segment_to_object.end()) return std::nullopt;
    return it->second;
  };
  const std::optional<int> a = object(edge.first);
  const std::optional<int> b = object(edge.second);
  if (!a || !b) return {Fate::kUnmatched, {}};
  if (*a == *b) return {Fate::kInternal, {}};
  return {Fate::kKept, {*a, *b}};
}

}  // namespace

reasoning::SupportProbabilities mapSupportToObjects(const reasoning::SupportGraph& graph,
                                                    const std::map<int, int>& segment_to_object,
                                                    SupportMappingReport* report) {
  for (const auto& [segment, object] : segment_to_object) {
    throwInputErrorUnless(object != kTableId, "segment " + std::to_string(segment) +
                                                  " is mapped to the table id");
  }
  SupportMappingReport r;
  std::map<std::pair<int, int>, int> sources;  // object pair -> distinct segment edges
  reasoning::SupportProbabilities p;
  for (const reasoning::SupportGraphEdge& e : graph.edges) {
    ++r.edges;
    const auto [fate, pair] = mapEdge({e.supporter, e.supported}, segment_to_object);
    if (fate == Fate::kInternal) ++r.internal_edges;
    if (fate == Fate::kUnmatched) ++r.unmatched_edges;
    if (fate != Fate::kKept) continue;
    ++sources[pair];
    double& q = p[pair];
    q = std::max(q, e.probability);
  }
  for (const auto& [pair, n] : sources) r.merged_pairs += n >= 2 ? 1 : 0;

  // The union over the samples, where the graph has them and some pair has several sources.
  const int analysed = static_cast<int>(graph.sample_edges.size()) - graph.failed_samples;
  if (r.merged_pairs > 0 && analysed > 0 && !graph.sample_edges.empty()) {
    std::map<std::pair<int, int>, int> counts;
    for (std::size_t i = 0; i < graph.sample_edges.size(); ++i) {
      std::set<std::pair<int, int>> hit;
      for (std::uint32_t k : graph.sample_edges[i]) {
        const reasoning::SupportGraphEdge& e = graph.edges.at(k);
        const auto [fate, pair] = mapEdge({e.supporter, e.supported}, segment_to_object);
        if (fate == Fate::kKept) hit.insert(pair);
      }
      for (const auto& pair : hit) ++counts[pair];
    }
    for (auto& [pair, q] : p) {
      q = std::min(1.0, static_cast<double>(counts[pair]) / analysed);
    }
  }
  if (report) *report = r;
  return p;
}

}  // namespace cairn::eval
