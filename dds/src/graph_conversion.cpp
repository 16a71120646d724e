#include "cairn/dds/graph_conversion.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "cairn/core/error.h"
#include "cairn/dds/scene_conversion.h"

namespace cairn::dds {
namespace {

bool sortedContains(const std::vector<int>& ids, int id) {
  return std::binary_search(ids.begin(), ids.end(), id);
}

}  // namespace

cairn_msgs::msg::SupportGraph toMsg(const SupportGraph& graph, const MessageHeader& header) {
  cairn_msgs::msg::SupportGraph msg;
  toMsg(graph, header, &msg);
  return msg;
}

void toMsg(const SupportGraph& graph, const MessageHeader& header,
           cairn_msgs::msg::SupportGraph* out) {
  cairn_msgs::msg::SupportGraph& msg = *out;
  // Checked first, so that a failure leaves *out as it was.
  throwInputErrorUnless(
      graph.sample_edges.empty() ||
          graph.sample_edges.size() == static_cast<std::size_t>(std::max(graph.samples, 0)),
      [&] {
        return "support graph: per-sample edges for " + std::to_string(graph.sample_edges.size()) +
               " samples, but " + std::to_string(graph.samples) + " samples";
      });
  throwInputErrorUnless(graph.sample_edges.edgeBound() <= graph.edges.size(), [&] {
    return "support graph: a sample has the edge index " +
           std::to_string(graph.sample_edges.edgeBound() - 1) + ", which is not among the " +
           std::to_string(graph.edges.size()) + " edges of the graph";
  });
  msg.header(toMsg(header));
  setSceneFields(graph.scene, &msg);
  msg.object_ids().assign(graph.objects.begin(), graph.objects.end());
  msg.probabilistic(graph.probabilistic);
  msg.method() = toString(graph.method);
  msg.samples(static_cast<std::uint32_t>(std::max(graph.samples, 0)));
  msg.seed(graph.seed);
  msg.failed_samples(static_cast<std::uint32_t>(std::max(graph.failed_samples, 0)));
  msg.lp_failures(static_cast<std::uint32_t>(std::max(graph.lp_failures, 0)));
  auto& edges = msg.edges();
  edges.resize(graph.edges.size());
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const SupportGraphEdge& e = graph.edges[k];
    edges[k].supporter(e.supporter);
    edges[k].supported(e.supported);
    edges[k].probability(e.probability);
    edges[k].count(static_cast<std::uint32_t>(std::max(e.count, 0)));
  }
  // The library keeps the sample edge sets in the message's layout: indices into the edge list.
  msg.sample_edge_offsets() = graph.sample_edges.offsets();
  msg.sample_edge_indices() = graph.sample_edges.indices();
  msg.warnings() = graph.warnings;
}

GraphMessage fromMsg(const cairn_msgs::msg::SupportGraph& msg, const MessageLimits& limits) {
  GraphMessage out;
  fromMsg(msg, limits, &out);
  return out;
}

void fromMsg(const cairn_msgs::msg::SupportGraph& msg, const MessageLimits& limits,
             GraphMessage* result) {
  const std::string what = "SupportGraph: ";
  GraphMessage& out = *result;
  out.header = fromMsg(msg.header(), limits);
  SupportGraph& g = out.graph;
  sceneFromMsg(msg, limits, &g.scene);
  g.scene.source = out.header.source;

  // The scene's objects are sorted by id (sceneFromMsg checks it) and object_ids must be
  // ascending: one merge walk finds each id among the fitted objects.
  throwInputErrorUnless(msg.object_ids().size() <= limits.max_objects,
                        [&] { return what + "object_ids: more than the object limit"; });
  int previous = kTableId;
  auto object = g.scene.objects.begin();
  for (int id : msg.object_ids()) {
    throwInputErrorUnless(
        id > previous, [&] { return what + "object_ids: not ascending at " + std::to_string(id); });
    while (object != g.scene.objects.end() && object->id < id) ++object;
    throwInputErrorUnless(object != g.scene.objects.end() && object->id == id && object->fit, [&] {
      return what + "object_ids: unknown id " + std::to_string(id) +
             " (not a fitted object of the scene)";
    });
    previous = id;
  }
  g.objects.assign(msg.object_ids().begin(), msg.object_ids().end());
  const std::vector<int>& known = g.objects;  // ascending (checked above)

  g.probabilistic = msg.probabilistic();
  throwInputErrorUnless(msg.method().size() <= limits.max_string,
                        [&] { return what + "method: too long"; });
  const auto method = supportMethodFromString(msg.method());
  throwInputErrorUnless(method.has_value(), [&] {
    return what + "method: unknown '" + msg.method() + "' (steq, steq-sp)";
  });
  g.method = *method;
  throwInputErrorUnless(msg.samples() <= limits.max_samples, [&] {
    return what + "samples: " + std::to_string(msg.samples()) + ", more than the limit " +
           std::to_string(limits.max_samples);
  });
  throwInputErrorUnless(msg.failed_samples() <= msg.samples() && msg.lp_failures() <= msg.samples(),
                        [&] { return what + "failed_samples / lp_failures exceed samples"; });
  g.samples = static_cast<int>(msg.samples());
  g.seed = msg.seed();
  g.failed_samples = static_cast<int>(msg.failed_samples());
  g.lp_failures = static_cast<int>(msg.lp_failures());

  throwInputErrorUnless(msg.edges().size() <= limits.max_edges, [&] {
    return what + std::to_string(msg.edges().size()) + " edges, more than the limit " +
           std::to_string(limits.max_edges);
  });
  g.edges.clear();
  g.edges.reserve(msg.edges().size());
  std::pair<int, int> last{-1, -1};
  for (std::size_t k = 0; k < msg.edges().size(); ++k) {
    const auto& m = msg.edges()[k];
    auto field = [&](const std::string& problem) {
      return [&, problem] {
        return what + "edges[" + std::to_string(k) + "] " + std::to_string(m.supporter()) + " -> " +
               std::to_string(m.supported()) + ": " + problem;
      };
    };
    throwInputErrorUnless(m.supporter() == kTableId || sortedContains(known, m.supporter()), [&] {
      return field("unknown supporter id " + std::to_string(m.supporter()))();
    });
    throwInputErrorUnless(sortedContains(known, m.supported()), [&] {
      return field("unknown supported id " + std::to_string(m.supported()))();
    });
    throwInputErrorUnless(m.supporter() != m.supported(), [&] { return field("self edge")(); });
    const std::pair<int, int> key{m.supporter(), m.supported()};
    throwInputErrorUnless(k == 0 || last < key,
                          [&] { return field("edges not sorted or repeated")(); });
    last = key;
    throwInputErrorUnless(
        std::isfinite(m.probability()) && m.probability() >= 0.0 && m.probability() <= 1.0, [&] {
          return field("probability " + std::to_string(m.probability()) + " is not in [0, 1]")();
        });
    throwInputErrorUnless(m.count() <= msg.samples(),
                          [&] { return field("count exceeds samples")(); });
    SupportGraphEdge e;
    e.supporter = m.supporter();
    e.supported = m.supported();
    e.probability = m.probability();
    e.count = static_cast<int>(m.count());
    g.edges.push_back(e);
  }

  // O(size), into the graph's own storage: offsets, index range, each sample a set.
  try {
    g.sample_edges.assign(msg.sample_edge_offsets(), msg.sample_edge_indices(), msg.samples(),
                          g.edges.size());
  } catch (const InputError& e) {
    throw InputError(what + "sample edges: " + e.what());
  }

  throwInputErrorUnless(msg.warnings().size() <= limits.max_edges,
                        [&] { return what + "warnings: more than the limit"; });
  for (const std::string& w : msg.warnings()) {
    throwInputErrorUnless(w.size() <= limits.max_string,
                          [&] { return what + "warnings: a line is too long"; });
  }
  g.warnings = msg.warnings();
}

}  // namespace cairn::dds
