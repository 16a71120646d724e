#include "cairn/reasoning/support_graph_io.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/core/json.h"
#include "cairn/core/json_read.h"
#include "cairn/core/limits.h"

namespace cairn::reasoning {
namespace {

const nlohmann::json& field(const nlohmann::json& j, const char* name) {
  return jsonField(j, name, "support graph");
}

int integerIn(const nlohmann::json& j, const std::string& what, long long lo, long long hi) {
  throwInputErrorUnless(j.is_number_integer(), "support graph " + what + " is not an integer");
  const long long v = j.get<long long>();
  throwInputErrorUnless(v >= lo && v <= hi, "support graph " + what + " is out of range");
  return static_cast<int>(v);
}

std::string nodeName(int id) { return id == kTableId ? "table" : std::to_string(id); }

}  // namespace

nlohmann::json toJson(const SupportGraph& graph, bool include_samples) {
  nlohmann::json j;
  j["format"] = SupportGraph::kFormat;
  j["method"] = graph.methodName();
  j["sample_method"] = toString(graph.method);
  j["samples"] = graph.samples;
  j["seed"] = graph.seed;
  j["failed_samples"] = graph.failed_samples;
  j["lp_failures"] = graph.lp_failures;
  if (graph.standing) {
    j["standing"] = {{"conditioned", graph.conditioned},
                     {"drawn", graph.drawn},
                     {"stood", graph.stood},
                     {"acceptance", graph.acceptance()},
                     {"effective_samples", graph.effectiveSampleSize()},
                     {"stood_as_drawn", graph.stood_as_drawn},
                     {"redraws", graph.redraws},
                     {"repair_analyses", graph.repair_analyses}};
    j["sample_draws"] = graph.sample_draws;
    if (!graph.sample_redraws.empty()) {
      nlohmann::json redraws = nlohmann::json::array();
      for (const auto& one : graph.sample_redraws) {
        nlohmann::json r = nlohmann::json::array();
        for (const ObjectRedraw& o : one) r.push_back({o.object, o.attempt});
        redraws.push_back(std::move(r));
      }
      j["sample_redraws"] = std::move(redraws);
    }
  }
  j["objects"] = graph.objects;
  j["scene"] = toJson(graph.scene);
  nlohmann::json edges = nlohmann::json::array();
  for (const auto& e : graph.edges) {
    edges.push_back({{"supporter", e.supporter},
                     {"supported", e.supported},
                     {"p", e.probability},
                     {"count", e.count}});
  }
  j["edges"] = edges;
  j["warnings"] = graph.warnings;
  if (include_samples) {
    nlohmann::json samples = nlohmann::json::array();
    for (std::size_t i = 0; i < graph.sample_edges.size(); ++i) {
      nlohmann::json one = nlohmann::json::array();
      for (const auto& [a, b] : graph.sampleEdgePairs(i)) one.push_back({a, b});
      samples.push_back(one);
    }
    j["sample_edges"] = samples;
  }
  return j;
}

SupportGraph supportGraphFromJson(const nlohmann::json& j) {
  const nlohmann::json& format = field(j, "format");
  throwInputErrorUnless(
      format.is_string() && format.get<std::string>() == SupportGraph::kFormat,
      std::string("support graph format is not \"") + SupportGraph::kFormat + "\"");
  SupportGraph g;
  const nlohmann::json& method = field(j, "method");
  const nlohmann::json& sample_method = field(j, "sample_method");
  throwInputErrorUnless(method.is_string() && sample_method.is_string(),
                        "support graph method / sample_method are not strings");
  const auto sm = supportMethodFromString(sample_method.get<std::string>());
  throwInputErrorUnless(sm.has_value(), "support graph sample_method \"" +
                                            sample_method.get<std::string>() + "\" is unknown");
  g.method = *sm;
  const std::string m = method.get<std::string>();
  throwInputErrorUnless(m == "prob" || m == "prob-rest" || m == sample_method.get<std::string>(),
                        "support graph method \"" + m +
                            "\" is unknown or contradicts "
                            "sample_method");
  g.probabilistic = m == "prob" || m == "prob-rest";
  g.standing = m == "prob-rest";
  g.samples = integerIn(field(j, "samples"), "samples", 1,
                        static_cast<long long>(limits::kMaxSamples));
  g.drawn = g.samples;
  if (g.standing) {
    const nlohmann::json& st = field(j, "standing");
    throwInputErrorUnless(st.is_object(), "support graph standing is not a JSON object");
    const nlohmann::json& conditioned = jsonField(st, "conditioned", "support graph standing");
    throwInputErrorUnless(conditioned.is_boolean(),
                          "support graph standing conditioned is not true/false");
    g.conditioned = conditioned.get<bool>();
    g.drawn = integerIn(jsonField(st, "drawn", "support graph standing"), "standing drawn",
                        g.samples, 2147483647);
    g.stood = integerIn(jsonField(st, "stood", "support graph standing"), "standing stood", 0,
                        g.drawn);
    const nlohmann::json& draws = field(j, "sample_draws");
    throwInputErrorUnless(draws.is_array() && static_cast<int>(draws.size()) == g.samples,
                          "support graph sample_draws must have one entry per sample");
    int previous = -1;
    for (const auto& d : draws) {
      const int i = integerIn(d, "sample_draws entry", 0, g.drawn - 1);
      throwInputErrorUnless(i > previous, "support graph sample_draws must be ascending");
      g.sample_draws.push_back(previous = i);
    }
    auto optionalCount = [&](const char* name, int hi) {
      return st.contains(name) ? integerIn(st[name], std::string("standing ") + name, 0, hi) : 0;
    };
    g.stood_as_drawn = optionalCount("stood_as_drawn", g.stood);
    g.redraws = optionalCount("redraws", 2147483647);
    g.repair_analyses = optionalCount("repair_analyses", 2147483647);
  }
  const nlohmann::json& seed = field(j, "seed");
  throwInputErrorUnless(
      seed.is_number_unsigned() || (seed.is_number_integer() && seed.get<long long>() >= 0),
      "support graph seed is not an unsigned integer");
  g.seed = seed.get<std::uint64_t>();
  if (j.contains("failed_samples")) {
    g.failed_samples = integerIn(j["failed_samples"], "failed_samples", 0, g.samples);
  }
  if (j.contains("lp_failures")) {
    g.lp_failures = integerIn(j["lp_failures"], "lp_failures", 0, g.samples);
  }
  const nlohmann::json& objects = field(j, "objects");
  throwInputErrorUnless(objects.is_array(), "support graph objects is not an array");
  requireJsonSizeAtMost(objects, limits::kMaxObjects, "kMaxObjects", "support graph objects");
  std::set<int> known;
  for (const auto& o : objects) {
    const int id = integerIn(o, "object id", 2, 2147483647);
    throwInputErrorUnless(known.insert(id).second,
                          "support graph object " + std::to_string(id) + " appears twice");
    g.objects.push_back(id);
  }
  std::sort(g.objects.begin(), g.objects.end());
  g.scene = perception::probabilisticSceneFromJson(field(j, "scene"));
  {
    std::set<int> fitted;
    for (const perception::ObjectDistribution& o : g.scene.objects) {
      if (o.fit) fitted.insert(o.id);
    }
    throwInputErrorUnless(fitted == known, [&] {
      auto list = [](const std::set<int>& ids) {
        std::string s;
        for (int id : ids) s += (s.empty() ? "" : ",") + std::to_string(id);
        return s.empty() ? std::string("none") : s;
      };
      return "support graph objects (" + list(known) + ") are not its scene's fitted objects (" +
             list(fitted) + ")";
    });
  }
  if (g.standing && j.contains("sample_redraws")) {
    const nlohmann::json& all = j["sample_redraws"];
    throwInputErrorUnless(all.is_array() && static_cast<int>(all.size()) == g.samples,
                          "support graph sample_redraws must have one entry per sample");
    for (std::size_t i = 0; i < all.size(); ++i) {
      const std::string what = "sample_redraws[" + std::to_string(i) + "]";
      throwInputErrorUnless(all[i].is_array(), "support graph " + what + " is not an array");
      requireJsonSizeAtMost(all[i], limits::kMaxObjects, "kMaxObjects", "support graph " + what);
      std::vector<ObjectRedraw> one;
      for (const auto& r : all[i]) {
        throwInputErrorUnless(r.is_array() && r.size() == 2,
                              "support graph " + what + " entries must be [object id, attempt]");
        ObjectRedraw o;
        o.object = integerIn(r[0], what + " object", 2, 2147483647);
        o.attempt = integerIn(r[1], what + " attempt", 1, 2147483647);
        throwInputErrorUnless(known.count(o.object) > 0,
                              "support graph " + what + " names unknown object " +
                                  std::to_string(o.object));
        throwInputErrorUnless(one.empty() || one.back().object < o.object,
                              "support graph " + what + " object ids must be ascending");
        one.push_back(o);
      }
      g.sample_redraws.push_back(std::move(one));
    }
  }
  auto checkPair = [&](int a, int b, const std::string& what) {
    throwInputErrorUnless(
        a == kTableId || known.count(a),
        "support graph " + what + " names unknown supporter " + std::to_string(a));
    throwInputErrorUnless(
        known.count(b), "support graph " + what + " names unknown supported " + std::to_string(b));
    throwInputErrorUnless(a != b, "support graph " + what + " is a self edge");
  };
  const nlohmann::json& edges = field(j, "edges");
  throwInputErrorUnless(edges.is_array(), "support graph edges is not an array");
  requireJsonSizeAtMost(edges, limits::kMaxEdges, "kMaxEdges", "support graph edges");
  const int analysed = g.samples - g.failed_samples;
  std::set<std::pair<int, int>> seen;
  for (size_t i = 0; i < edges.size(); ++i) {
    const std::string what = "edges[" + std::to_string(i) + "]";
    const nlohmann::json& e = edges[i];
    throwInputErrorUnless(
        e.is_object() && e.contains("supporter") && e.contains("supported") && e.contains("p"),
        "support graph " + what + " needs supporter, supported and p");
    SupportGraphEdge edge;
    edge.supporter = integerIn(e["supporter"], what + " supporter", 1, 2147483647);
    edge.supported = integerIn(e["supported"], what + " supported", 2, 2147483647);
    checkPair(edge.supporter, edge.supported, what);
    throwInputErrorUnless(e["p"].is_number(), "support graph " + what + " p is not a number");
    edge.probability = e["p"].get<double>();
    throwInputErrorUnless(
        std::isfinite(edge.probability) && edge.probability >= 0.0 && edge.probability <= 1.0,
        "support graph " + what + " p is not in [0, 1]");
    edge.count = e.contains("count") ? integerIn(e["count"], what + " count", 0, analysed)
                                     : static_cast<int>(std::lround(edge.probability * analysed));
    // P is count / analysed samples (as estimateSupportGraph writes it).
    throwInputErrorUnless(!g.probabilistic || analysed <= 0 ||
                              std::abs(edge.probability - double(edge.count) / analysed) <= 1e-9,
                          [&] {
                            return "support graph " + what + " p = " +
                                   std::to_string(edge.probability) + " contradicts its count " +
                                   std::to_string(edge.count) + " of " + std::to_string(analysed) +
                                   " analysed samples";
                          });
    throwInputErrorUnless(seen.insert({edge.supporter, edge.supported}).second,
                          "support graph " + what + " repeats an edge");
    g.edges.push_back(edge);
  }
  std::sort(
      g.edges.begin(), g.edges.end(), [](const SupportGraphEdge& x, const SupportGraphEdge& y) {
        return std::make_pair(x.supporter, x.supported) < std::make_pair(y.supporter, y.supported);
      });
  if (j.contains("warnings")) {
    throwInputErrorUnless(j["warnings"].is_array(), "support graph warnings is not an array");
    for (const auto& w : j["warnings"]) {
      throwInputErrorUnless(w.is_string(), "support graph warnings must be strings");
      g.warnings.push_back(w.get<std::string>());
    }
  }
  if (j.contains("sample_edges")) {
    const nlohmann::json& samples = j["sample_edges"];
    throwInputErrorUnless(samples.is_array() && static_cast<int>(samples.size()) == g.samples,
                          "support graph sample_edges must have one entry per sample");
    std::vector<std::vector<std::pair<int, int>>> per_sample;
    per_sample.reserve(samples.size());
    for (size_t i = 0; i < samples.size(); ++i) {
      const std::string what = "sample_edges[" + std::to_string(i) + "]";
      throwInputErrorUnless(samples[i].is_array(), "support graph " + what + " is not an array");
      std::vector<std::pair<int, int>> one;
      for (const auto& e : samples[i]) {
        throwInputErrorUnless(e.is_array() && e.size() == 2,
                              "support graph " + what + " has an entry that is not [A, B]");
        const int a = integerIn(e[0], what + " supporter", 1, 2147483647);
        const int b = integerIn(e[1], what + " supported", 2, 2147483647);
        checkPair(a, b, what);
        one.emplace_back(a, b);
      }
      per_sample.push_back(std::move(one));
    }
    g.setSampleEdges(per_sample);  // each edge must be one of "edges"
    std::map<std::pair<int, int>, int> counted;
    for (const auto& one : per_sample) {
      for (const auto& pair : one) ++counted[pair];
    }
    for (const SupportGraphEdge& e : g.edges) {
      const int n = counted[{e.supporter, e.supported}];
      throwInputErrorUnless(n == e.count, [&] {
        return "support graph edge " + std::to_string(e.supporter) + " -> " +
               std::to_string(e.supported) + " has count " + std::to_string(e.count) + " but " +
               std::to_string(n) + " of its sample_edges have it";
      });
    }
  }
  return g;
}

std::string toDot(const SupportGraph& graph) {
  std::ostringstream out;
  out << "digraph support {\n";
  out << "  // cairn support graph: method " << graph.methodName() << ", samples " << graph.samples
      << ", seed " << graph.seed << "\n";
  out << "  rankdir=BT;\n  node [shape=ellipse];\n";
  out << "  \"table\" [shape=box, label=\"table\"];\n";
  for (int id : graph.objects) {
    std::string type;
    for (const auto& o : graph.scene.objects) {
      if (o.id == id && o.fit && !o.distribution.empty()) {
        type = toString(o.distribution.mostLikelyType());
      }
    }
    out << "  \"" << id << "\" [label=\"" << id << (type.empty() ? "" : "\\n" + type) << "\"];\n";
  }
  out << std::fixed;
  for (const auto& e : graph.edges) {
    out << "  \"" << nodeName(e.supporter) << "\" -> \"" << nodeName(e.supported) << "\" [label=\""
        << std::setprecision(2) << e.probability << "\", penwidth=" << std::setprecision(2)
        << 0.5 + 4.5 * e.probability << "];\n";
  }
  out << "}\n";
  return out.str();
}

}  // namespace cairn::reasoning
