#include "cairn/reasoning/support_graph.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

#include "cairn/core/error.h"
#include "cairn/core/limits.h"

namespace cairn {
namespace {

bool fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

struct SampleOutcome {
  std::vector<std::pair<int, int>> edges;
  bool failed = false;
  bool lp_failed = false;
  std::string problem;
};

std::vector<std::pair<int, int>> edgePairs(const SupportRelation& r) {
  std::vector<std::pair<int, int>> out;
  out.reserve(r.edges.size());
  for (const auto& e : r.edges) out.emplace_back(e.supporter, e.supported);
  return out;  // already sorted
}

// The edge of `key` in graph.edges (sorted by key); edges.size() when absent.
std::size_t edgeIndex(const std::vector<SupportGraphEdge>& edges, const std::pair<int, int>& key) {
  const auto it = std::lower_bound(edges.begin(), edges.end(), key,
                                   [](const SupportGraphEdge& e, const std::pair<int, int>& k) {
                                     return std::make_pair(e.supporter, e.supported) < k;
                                   });
  if (it == edges.end() || it->supporter != key.first || it->supported != key.second) {
    return edges.size();
  }
  return static_cast<std::size_t>(it - edges.begin());
}

// graph->sample_edges from per-sample pair lists (each a set), mapped onto graph->edges.
template <class PairsOf, class Count>
void setSampleEdgesFrom(Count samples, PairsOf&& pairs_of, SupportGraph* graph) {
  std::size_t total = 0;
  for (Count i = 0; i < samples; ++i) total += pairs_of(i).size();
  graph->sample_edges.clear();
  graph->sample_edges.reserve(static_cast<std::size_t>(samples), total);
  std::vector<std::uint32_t> one;
  for (Count i = 0; i < samples; ++i) {
    one.clear();
    for (const auto& e : pairs_of(i)) {
      const std::size_t k = edgeIndex(graph->edges, e);
      // Per sample and edge: the message is built only on failure.
      if (k >= graph->edges.size()) {
        throw InputError("support graph: sample " + std::to_string(i) + " has the edge " +
                         std::to_string(e.first) + " -> " + std::to_string(e.second) +
                         ", which is not among the graph's edges");
      }
      one.push_back(static_cast<std::uint32_t>(k));
    }
    std::sort(one.begin(), one.end());
    if (std::adjacent_find(one.begin(), one.end()) != one.end()) {
      throw InputError("support graph: sample " + std::to_string(i) + ": an edge repeats");
    }
    graph->sample_edges.append(one.data(), one.data() + one.size());
  }
}

void recordSampleEdges(const std::vector<SampleOutcome>& outcomes, SupportGraph* graph) {
  setSampleEdgesFrom(
      outcomes.size(), [&](std::size_t i) -> const auto& { return outcomes[i].edges; }, graph);
}

void checkSceneFrame(const ProbabilisticScene& scene) {
  const std::string why = scene.table.problem();
  throwInputErrorUnless(why.empty(), "probabilistic scene table: " + why);
  throwInputErrorUnless(scene.gravity.allFinite() && scene.gravity.norm() > 1e-9,
                        "probabilistic scene gravity must be a finite non-zero vector");
}

}  // namespace

bool SupportGraphOptions::isValid(std::string* why) const {
  if (samples < 1) return fail(why, "support graph samples (m) must be >= 1");
  if (static_cast<std::uint64_t>(samples) > limits::kMaxSamples) {
    return fail(why, "support graph samples (m) " + std::to_string(samples) +
                         " exceeds the limit of " + std::to_string(limits::kMaxSamples) +
                         " (cairn::limits::kMaxSamples)");
  }
  if (threads < 0) return fail(why, "support graph threads must be >= 0");
  return analysis.isValid(why);
}

double SupportGraph::probability(int a, int b) const {
  for (const auto& e : edges) {
    if (e.supporter == a && e.supported == b) return e.probability;
  }
  return 0.0;
}

std::vector<std::pair<int, int>> SupportGraph::sampleEdgePairs(std::size_t i) const {
  std::vector<std::pair<int, int>> out;
  const SampleEdgeSets::Sample s = sample_edges[i];
  out.reserve(s.size());
  for (std::uint32_t k : s) out.emplace_back(edges[k].supporter, edges[k].supported);
  return out;
}

void SupportGraph::setSampleEdges(const std::vector<std::vector<std::pair<int, int>>>& per_sample) {
  setSampleEdgesFrom(
      per_sample.size(), [&](std::size_t i) -> const auto& { return per_sample[i]; }, this);
}

SupportProbabilities SupportGraph::probabilities() const {
  SupportProbabilities p;
  for (const auto& e : edges) p[{e.supporter, e.supported}] = e.probability;
  return p;
}

Scene SupportGraph::sampleScene(int i) const {
  throwInputErrorUnless(probabilistic, "a deterministic support graph has no samples");
  throwInputErrorUnless(i >= 0 && i < samples, "sample index " + std::to_string(i) +
                                                   " is out of range [0, " +
                                                   std::to_string(samples) + ")");
  Rng rng(splitSeed(seed, static_cast<std::uint64_t>(i)));
  return scene.sample(rng);
}

SupportGraph estimateSupportGraph(const ProbabilisticScene& scene,
                                  const SupportGraphOptions& options) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("support graph options: " + why);
  checkSceneFrame(scene);
  SupportGraph graph;
  graph.scene = scene;
  graph.probabilistic = true;
  graph.method = options.method;
  graph.samples = options.samples;
  graph.seed = options.seed;
  for (const auto& o : scene.objects) {
    if (o.fit) graph.objects.push_back(o.id);
  }
  std::sort(graph.objects.begin(), graph.objects.end());

  SupportAnalysisOptions analysis = options.analysis;
  analysis.method = options.method;
  analysis.report_motionless = false;
  analysis.equilibrium.verdicts_only = true;  // the samples keep only their edges
  // One cache of LP bases for all samples, on every thread: a structure one thread met decides
  // the other's LPs too (test57, m = 1000, 2 threads: CLP ran 1074 times with a cache per
  // thread).
  if (!analysis.equilibrium.basis_cache) analysis.equilibrium.basis_cache = makeLpBasisCache();

  const int m = options.samples;
  std::vector<SampleOutcome> outcomes(m);
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  std::mutex progress_mutex;
  int done = 0;
  auto worker = [&] {
    for (int i = next++; i < m; i = next++) {
      SampleOutcome& out = outcomes[i];
      try {
        Rng rng(splitSeed(options.seed, static_cast<std::uint64_t>(i)));
        const Scene sample = scene.sample(rng);
        const SupportRelation r = analyzeSupport(sample, analysis);
        out.edges = edgePairs(r);
        out.lp_failed = r.lp_status != EquilibriumStatus::kOk;
      } catch (const InputError& e) {
        out.failed = true;
        out.problem = e.what();
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = m;
      }
      if (options.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        options.progress(++done, m);
      }
    }
  };
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min(threads, m));
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);

  std::map<std::pair<int, int>, int> counts;
  std::string first_problem;
  for (auto& out : outcomes) {
    if (out.failed) {
      ++graph.failed_samples;
      if (first_problem.empty()) first_problem = out.problem;
    }
    if (out.lp_failed) ++graph.lp_failures;
    for (const auto& e : out.edges) ++counts[e];
  }
  const int analysed = m - graph.failed_samples;
  for (const auto& [key, count] : counts) {
    SupportGraphEdge e;
    e.supporter = key.first;
    e.supported = key.second;
    e.count = count;
    e.probability = analysed > 0 ? static_cast<double>(count) / analysed : 0.0;
    graph.edges.push_back(e);
  }
  recordSampleEdges(outcomes, &graph);
  if (graph.failed_samples > 0) {
    graph.warnings.push_back(std::to_string(graph.failed_samples) + " of " + std::to_string(m) +
                             " samples could not be analysed (first: " + first_problem + ")");
  }
  if (graph.lp_failures > 0) {
    graph.warnings.push_back("an equilibrium LP failed in " + std::to_string(graph.lp_failures) +
                             " of " + std::to_string(m) + " samples");
  }
  if (graph.objects.empty()) graph.warnings.push_back("the scene has no fitted objects");
  return graph;
}

SupportGraph deterministicSupportGraph(const ProbabilisticScene& scene,
                                       const SupportAnalysisOptions& options,
                                       SupportRelation* relation) {
  checkSceneFrame(scene);
  const Scene best = scene.bestScene();
  SupportRelation r = analyzeSupport(best, options);
  SupportGraph graph;
  graph.scene = scene;
  graph.probabilistic = false;
  graph.method = options.method;
  graph.samples = 1;
  graph.seed = 0;
  for (const auto& o : best.objects) graph.objects.push_back(o.id);
  std::sort(graph.objects.begin(), graph.objects.end());
  for (const auto& e : r.edges) graph.edges.push_back({e.supporter, e.supported, 1.0, 1});
  graph.setSampleEdges({edgePairs(r)});
  graph.lp_failures = r.lp_status != EquilibriumStatus::kOk ? 1 : 0;
  graph.warnings = r.warnings;
  if (relation) *relation = std::move(r);
  return graph;
}

}  // namespace cairn
