#include "cairn/reasoning/support_graph.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "cairn/core/error.h"
#include "cairn/core/limits.h"
#include "cairn/core/precondition.h"
#include "cairn/reasoning/contact_detector.h"
#include "cairn/reasoning/standing.h"
#include "standing_excuse.h"

namespace cairn::reasoning {
namespace {

bool fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

struct SampleOutcome {
  std::vector<std::pair<int, int>> edges;
  bool failed = false;
  bool lp_failed = false;
  bool stands = false;         // standing posterior: every conditioned object at rest
  // Standing posterior, the at-rest verdicts (standing.h): the objects whose own part fails
  // and the pairs that interpenetrate.
  std::vector<int> unbalanced;
  std::vector<std::pair<int, int>> interpenetrating;
  std::vector<ObjectRedraw> redraws;  // standing posterior: the objects redrawn, ascending ids
  std::vector<int> excused;  // standing posterior: objects left out of the condition, ascending
  bool stood_as_drawn = false;  // standing posterior: at rest before any redraw
  int rounds = 0;                     // standing posterior: redraw rounds analysed
  std::string problem;
  // Standing posterior, until the draw is finished (finishDraw): its scene and contacts (a
  // repair round re-detects only the redrawn objects' pairs; a draw that stands is analysed
  // for its edges with them).
  struct Drawn {
    Scene scene;
    std::vector<Contact> contacts;
  };
  std::unique_ptr<Drawn> drawn;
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

void checkSceneFrame(const perception::ProbabilisticScene& scene) {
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
  if (!(max_draws >= 1.0 && max_draws <= 1000.0)) {
    return fail(why, "support graph max_draws must be in [1, 1000] (a multiple of samples)");
  }
  if (!(max_analyses == 0.0 || (max_analyses >= 1.0 && max_analyses <= 1000.0))) {
    return fail(why, "support graph max_analyses must be 0 (no limit) or in [1, 1000]");
  }
  if (threads < 0) return fail(why, "support graph threads must be >= 0");
  if (max_redraw_rounds < 0 || max_redraw_rounds > 100) {
    return fail(why, "support graph max_redraw_rounds must be in [0, 100]");
  }
  if (separation_draws < 1 || separation_draws > 1000) {
    return fail(why, "support graph separation_draws must be in [1, 1000]");
  }
  if (!(fit_error_prior >= 0.0 && fit_error_prior <= 0.5)) {
    return fail(why, "support graph fit_error_prior must be in [0, 0.5]");
  }
  if (min_effective_samples < 1) {
    return fail(why, "support graph min_effective_samples must be >= 1");
  }
  return analysis.isValid(why);
}

double SupportGraph::probability(int a, int b) const {
  for (const auto& e : edges) {
    if (e.supporter == a && e.supported == b) return e.probability;
  }
  return 0.0;
}

std::vector<std::pair<int, int>> SupportGraph::sampleEdgePairs(std::size_t i) const {
  requirePrecondition(sample_edges.edgeBound() <= edges.size(),
                      "SupportGraph::sampleEdgePairs: sample_edges index into edges");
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
  if (conditioned) return standingDraw(scene, seed, drawOf(i), redrawsOf(i));
  Rng rng(splitSeed(seed, static_cast<std::uint64_t>(drawOf(i))));
  return scene.sample(rng, false);
}

const std::vector<ObjectRedraw>& SupportGraph::redrawsOf(int i) const {
  static const std::vector<ObjectRedraw> kNone;
  return sample_redraws.empty() ? kNone : sample_redraws[static_cast<std::size_t>(i)];
}

std::vector<double> SupportGraph::sampleWeights() const {
  // A failed sample has no edges (and a graph with failures says how many).
  const int n = static_cast<int>(sample_edges.size());
  std::vector<bool> failed(static_cast<std::size_t>(n), false);
  int analysed = n;
  if (failed_samples > 0 && !objects.empty()) {
    for (int i = 0; i < n; ++i) {
      failed[i] = sample_edges[i].empty();
      analysed -= failed[i] ? 1 : 0;
    }
  }
  std::vector<double> w;
  if (analysed <= 0) return w;
  w.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) w.push_back(failed[i] ? 0.0 : 1.0 / analysed);
  return w;
}

double SupportGraph::effectiveSampleSize() const {
  double sum = 0.0, sum2 = 0.0;
  for (double w : sampleWeights()) sum += w, sum2 += w * w;
  return sum2 > 0.0 ? sum * sum / sum2 : 0.0;
}

std::string SupportGraph::methodName() const {
  if (!probabilistic) return toString(method);
  return standing ? "prob-rest" : "prob";
}

namespace {

// Runs fn(i) for i in [from, to) on `threads` threads (0: all cores). fn handles its own
// InputErrors; any other exception stops the work and is rethrown.
template <class Fn>
void parallelDraws(int threads, int from, int to, Fn&& fn) {
  std::atomic<int> next{from};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (int i = next++; i < to; i = next++) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = to;
      }
    }
  };
  const int count = to - from;
  if (threads <= 0) threads = static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min(threads, count));
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
}

// Analyses one sampled scene into *out (an InputError marks it failed). With `contacts`: on
// return, the scene's contacts (empty when it failed); with `given` too, on entry the scene's
// contacts (findContacts' result, e.g. from updateContacts), which are not detected again.
void analyseInto(const Scene& sample, const SupportAnalysisOptions& analysis, SampleOutcome* out,
                 std::vector<Contact>* contacts = nullptr, bool given = false) {
  try {
    SupportRelation r = given ? analyzeSupport(sample, std::move(*contacts), analysis)
                              : analyzeSupport(sample, analysis);
    out->edges = edgePairs(r);
    out->lp_failed = r.lp_status != EquilibriumStatus::kOk;
    out->unbalanced.clear();
    out->interpenetrating.clear();
    if (analysis.check_rest) {
      out->unbalanced = unbalancedObjects(r);
      out->interpenetrating = interpenetratingPairs(r);
    }
    if (contacts) *contacts = std::move(r.contacts);
  } catch (const InputError& e) {
    out->failed = true;
    out->problem = e.what();
    if (contacts) contacts->clear();
  }
}

// What a draw leaves out of the condition (both ascending): objects whose rest is not
// conditioned on (their volume is), and pairs that interpenetrate in every pilot draw.
struct LeftOut {
  const std::vector<int>& objects;
  const std::vector<std::pair<int, int>>& pairs;
};

// The objects of the outcome not at rest that the condition covers (standing.h).
std::vector<int> conditionedNotAtRest(const SampleOutcome& out, const LeftOut& left_out) {
  std::vector<std::pair<int, int>> pairs;
  std::set_difference(out.interpenetrating.begin(), out.interpenetrating.end(),
                      left_out.pairs.begin(), left_out.pairs.end(), std::back_inserter(pairs));
  return objectsNotAtRest(out.unbalanced, pairs, left_out.objects);
}

// The objects redrawn for the failing ones (ascending ids): each failing object and each
// object whose bounding disc across gravity overlaps a failing one's, the objects that may
// carry it or lean on it: its rest may depend on their draws (a post that falls short of the
// plank it carries leaves the plank tipping; redrawing the plank alone would only find it
// wedged in some unlikely way). Objects in `left_out` are not redrawn.
std::vector<int> redrawBlock(const Scene& s, const std::vector<int>& failing,
                             const std::vector<int>& left_out) {
  const Eigen::Vector3d down = s.gravity.normalized();
  auto disc = [&](const SceneObject& o) {
    const Eigen::AlignedBox3d b = o.primitive.bounds();
    const Eigen::Vector3d c = b.center();
    return std::make_pair(Eigen::Vector3d(c - c.dot(down) * down), 0.5 * b.diagonal().norm());
  };
  std::vector<int> out = failing;
  for (int id : failing) {
    const int k = s.indexOf(id);
    if (k < 0) continue;
    const auto [cf, rf] = disc(s.objects[static_cast<std::size_t>(k)]);
    for (std::size_t j = 0; j < s.objects.size(); ++j) {
      const SceneObject& o = s.objects[j];
      if (o.id == id || std::binary_search(left_out.begin(), left_out.end(), o.id)) continue;
      const auto [c, r] = disc(o);
      if ((c - cf).norm() < r + rf) out.push_back(o.id);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Whether one of `contacts` is an object of `block` (ascending) interpenetrating another
// object (standing.h), in a pair not left out.
bool blockInterpenetrates(const std::vector<Contact>& contacts, const std::vector<int>& block,
                          const LeftOut& left_out, const ContactOptions& options) {
  for (const Contact& c : contacts) {
    if (!interpenetrates(c, options) ||
        std::binary_search(left_out.pairs.begin(), left_out.pairs.end(),
                           std::make_pair(c.body_a, c.body_b))) {
      continue;
    }
    if (std::binary_search(block.begin(), block.end(), c.body_a) ||
        std::binary_search(block.begin(), block.end(), c.body_b)) {
      return true;
    }
  }
  return false;
}

// The standing posterior's repair of draw d (support_graph.h): rounds of redrawing the objects
// the condition covers that are not at rest and redrawBlock's, each round analysed for the
// verdicts only (`analysis` has rest_only), until all are at rest or `rounds` are spent. Within
// a round the block is drawn again, up to `separation_draws` times in all, while one of its
// objects interpenetrates another (contacts only, no analysis): rejection of the block's draws
// on that part of the condition before the round's analysis decides the rest. The draw's scene
// and contacts are *drawn, updated here. Each round changes the redrawn objects only: the scene
// is standingDraw(scene, seed, d, out->redraws) (`fitted`: the distribution of each sampled
// object, in scene order), and only the redrawn objects' contacts are detected again.
void repairDraw(const std::vector<const perception::PrimitiveDistribution*>& fitted,
                std::uint64_t seed, const SupportAnalysisOptions& analysis,
                const LeftOut& left_out, int rounds, int separation_draws, int d,
                SampleOutcome::Drawn* drawn, SampleOutcome* out) {
  std::vector<int> failing = conditionedNotAtRest(*out, left_out);
  if (out->failed || failing.empty() || rounds <= 0) return;
  Scene& current = drawn->scene;
  std::vector<Contact>& contacts = drawn->contacts;
  std::map<int, int> attempts;  // id -> redraws so far
  std::vector<Contact> redrawn;  // the contacts of the block's last draw
  while (!out->failed && !failing.empty() && out->rounds < rounds) {
    const std::vector<int> block = redrawBlock(current, failing, left_out.objects);
    try {
      for (int t = 1;; ++t) {
        for (int id : block) {
          const int a = ++attempts[id];
          const auto k = static_cast<std::size_t>(current.indexOf(id));
          current.objects[k].primitive = redrawObject(*fitted[k], seed, d, id, a);
        }
        redrawn = updateContacts(current, contacts, block, analysis.contact);
        if (t >= separation_draws ||
            !blockInterpenetrates(redrawn, block, left_out, analysis.contact)) {
          break;
        }
      }
    } catch (const InputError& e) {
      out->failed = true;
      out->problem = e.what();
      break;
    }
    out->redraws.clear();
    for (const auto& [id, a] : attempts) out->redraws.push_back(ObjectRedraw{id, a});
    contacts = std::move(redrawn);
    analyseInto(current, analysis, out, &contacts, /*given=*/true);
    ++out->rounds;
    failing = conditionedNotAtRest(*out, left_out);
  }
}

// Finishes draw d of the standing posterior, analysed so far for its verdicts only
// (`rest_analysis`): its repair (with `rounds` > 0), then, when every object the condition
// covers is at rest, the full analysis (`analysis`) of its final scene with its contacts, for
// its edges. The verdicts are the full analysis's (SupportAnalysisOptions::rest_only), so the
// result is that of analysing every round in full. Releases out->drawn.
void finishDraw(const std::vector<const perception::PrimitiveDistribution*>& fitted,
                std::uint64_t seed, const SupportAnalysisOptions& rest_analysis,
                const SupportAnalysisOptions& analysis, const LeftOut& left_out, int rounds,
                int separation_draws, int d, SampleOutcome* out) {
  const std::unique_ptr<SampleOutcome::Drawn> drawn = std::move(out->drawn);
  if (!drawn || out->failed) return;
  repairDraw(fitted, seed, rest_analysis, left_out, rounds, separation_draws, d, drawn.get(),
             out);
  out->stands = !out->failed && conditionedNotAtRest(*out, left_out).empty();
  if (!out->stands) return;
  try {
    const SupportRelation r = analyzeSupport(drawn->scene, std::move(drawn->contacts), analysis);
    out->edges = edgePairs(r);
    out->lp_failed = r.lp_status != EquilibriumStatus::kOk;
  } catch (const InputError& e) {
    out->failed = true;
    out->stands = false;
    out->problem = e.what();
  }
}

// An object at rest in none of the pilot's draws as drawn (excused in every draw: `excuse`
// p = 1) may still come to rest once the objects it touches are redrawn (a board whose hidden
// underside is drawn through the posts it lies on): the first 50 pilot draws (`outcomes`, all
// of them at the default m = 200: whether an object can come to rest at all does not depend on
// m, the trial's cost would) are repaired on trial with no object excused, and the objects at
// rest in one of them are conditioned on after all (removed from *excuse), unless then too few
// draws would stand for an estimate (`enough`, at the trial's acceptance over the `budget`).
// Deterministic per draw: reproducible by seed and independent of the thread count.
void rescueNeverAtRest(const std::vector<const perception::PrimitiveDistribution*>& fitted,
                       const SupportGraphOptions& options,
                       const SupportAnalysisOptions& rest_analysis,
                       const std::vector<SampleOutcome>& outcomes,
                       const std::vector<std::pair<int, int>>& inseparable, int budget,
                       int enough, detail::ExcuseProbabilities* excuse) {
  std::vector<int> never;  // excused in every draw, ascending
  for (const auto& [id, p] : *excuse) {
    if (p >= 1.0) never.push_back(id);
  }
  if (never.empty() || options.max_redraw_rounds <= 0) return;
  const std::vector<int> none;
  std::vector<SampleOutcome> trial(std::min<std::size_t>(outcomes.size(), 50));
  parallelDraws(options.threads, 0, static_cast<int>(trial.size()), [&](int i) {
    const SampleOutcome& from = outcomes[static_cast<std::size_t>(i)];
    SampleOutcome& out = trial[static_cast<std::size_t>(i)];
    out.failed = from.failed || !from.drawn;
    if (out.failed) return;
    out.unbalanced = from.unbalanced;
    out.interpenetrating = from.interpenetrating;
    SampleOutcome::Drawn copy = *from.drawn;
    repairDraw(fitted, options.seed, rest_analysis, {none, inseparable},
               options.max_redraw_rounds, options.separation_draws, i, &copy, &out);
  });
  std::vector<int> rests;  // of `never`, at rest in some repaired trial draw
  for (const SampleOutcome& out : trial) {
    if (out.failed) continue;
    const std::vector<int> failing = conditionedNotAtRest(out, {none, inseparable});
    for (int id : never) {
      if (!std::binary_search(failing.begin(), failing.end(), id)) rests.push_back(id);
    }
  }
  std::sort(rests.begin(), rests.end());
  rests.erase(std::unique(rests.begin(), rests.end()), rests.end());
  std::vector<int> still;  // excused in every draw after all
  std::set_difference(never.begin(), never.end(), rests.begin(), rests.end(),
                      std::back_inserter(still));
  int analysed = 0, stood = 0;
  for (const SampleOutcome& out : trial) {
    if (out.failed) continue;
    ++analysed;
    stood += conditionedNotAtRest(out, {still, inseparable}).empty() ? 1 : 0;
  }
  if (analysed == 0 || static_cast<double>(stood) / analysed * budget < enough) return;
  excuse->erase(std::remove_if(excuse->begin(), excuse->end(),
                               [&](const std::pair<int, double>& e) {
                                 return std::binary_search(rests.begin(), rests.end(), e.first);
                               }),
                excuse->end());
}

}  // namespace

SupportGraph estimateSupportGraph(const perception::ProbabilisticScene& scene,
                                  const SupportGraphOptions& options) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("support graph options: " + why);
  checkSceneFrame(scene);
  SupportGraph graph;
  graph.scene = scene;
  graph.probabilistic = true;
  graph.method = options.method;
  graph.seed = options.seed;
  graph.standing = options.standing;
  for (const auto& o : scene.objects) {
    if (o.fit) graph.objects.push_back(o.id);
  }
  std::sort(graph.objects.begin(), graph.objects.end());

  SupportAnalysisOptions analysis = options.analysis;
  analysis.method = options.method;
  analysis.report_motionless = false;
  analysis.check_rest = options.standing;
  analysis.equilibrium.verdicts_only = true;  // the samples keep only their edges
  // One cache of LP bases for all samples, on every thread: a structure one thread met decides
  // the other's LPs too (test57, m = 1000, 2 threads: CLP ran 1074 times with a cache per
  // thread).
  if (!analysis.equilibrium.basis_cache) analysis.equilibrium.basis_cache = makeLpBasisCache();
  // The standing posterior's draws and redraw rounds: the verdicts only, until a draw stands.
  SupportAnalysisOptions rest_analysis = analysis;
  rest_analysis.rest_only = true;

  const int m = options.samples;
  std::vector<const perception::PrimitiveDistribution*>
      fitted;  // of each sampled object, in scene order
  for (const auto& o : scene.objects) {
    if (o.fit) fitted.push_back(&o.distribution);
  }
  std::vector<SampleOutcome> outcomes;
  std::mutex progress_mutex;
  int progress_done = 0;  // draws reported to options.progress (the first m)
  // Draw i as drawn: the paper's prior (prob, and prob-rest's fallback) or the reach prior.
  auto analyseDraws = [&](bool reach, int from, int to) {
    parallelDraws(options.threads, from, to, [&](int i) {
      SampleOutcome& out = outcomes[static_cast<std::size_t>(i)];
      out = SampleOutcome{};
      Rng rng(splitSeed(options.seed, static_cast<std::uint64_t>(i)));
      Scene s = scene.sample(rng, reach);
      if (!options.standing || !reach) {
        analyseInto(s, analysis, &out);
      } else {  // the verdicts only; the draw keeps its scene and contacts (finishDraw)
        std::vector<Contact> contacts;
        analyseInto(s, rest_analysis, &out, &contacts);
        if (!out.failed) {
          out.drawn.reset(new SampleOutcome::Drawn{std::move(s), std::move(contacts)});
        }
      }
      if (options.progress && i < m) {
        // At most m reports: the fallback analyses draws 0 .. m-1 again.
        std::lock_guard<std::mutex> lock(progress_mutex);
        if (progress_done < m) options.progress(++progress_done, m);
      }
    });
  };
  // The draws (support_graph.h): prob, m; prob-rest, rounds sized by the acceptance so far
  // until m stand, the budget is spent or cannot give `enough`. Each draw excuses objects from
  // the condition by the fit error prior and the objects' rest in the pilot's draws as drawn
  // (standing_excuse.h).
  const int budget = options.standing
                         ? std::max(m, static_cast<int>(std::min(
                                           std::ceil(options.max_draws * m), 2147483647.0)))
                         : m;
  detail::ExcuseProbabilities excuse;  // after the pilot
  std::vector<std::pair<int, int>> inseparable;  // after the pilot, ascending
  std::vector<std::pair<int, int>> pilot_at_rest;  // (id, pilot draws at rest as drawn)
  int pilot_analysed = 0;
  const int enough = std::max(1, std::min(options.min_effective_samples, m));
  // The analysis budget (max_analyses; 0: none): draws are used in index order until their
  // analyses (1 + redraw rounds each) reach it, so the cut does not depend on the rounds' sizes.
  const double analysis_budget =
      options.standing && options.max_analyses > 0.0 ? options.max_analyses * m : 0.0;
  int drawn = 0, stood = 0;
  double analyses = 0.0;  // of the draws used so far
  auto spent = [&] { return analysis_budget > 0.0 && analyses >= analysis_budget; };
  // Draws still to come within both budgets, at the analyses per draw so far.
  auto drawsLeft = [&] {
    double left = budget - drawn;
    if (analysis_budget > 0.0 && drawn > 0) {
      left = std::min(left, std::ceil((analysis_budget - analyses) / (analyses / drawn)));
    }
    return left;
  };
  auto hopeless = [&] {  // the budget's expected standing draws at the acceptance so far
    if (analysis_budget <= 0.0) return static_cast<double>(stood) / drawn * budget < enough;
    return stood + static_cast<double>(stood) / drawn * drawsLeft() < enough;
  };
  // Within a round: even the acceptance's upper bound (Wilson, z = 2: exceeded with
  // probability ~2 %) cannot bring the rest of the budget to `enough` standing draws.
  auto surelyHopeless = [&] {
    const double n = drawn, z2 = 4.0, p = stood / n;
    const double upper =
        (p + z2 / (2 * n) + std::sqrt(z2 * (p * (1 - p) / n + z2 / (4 * n * n)))) / (1 + z2 / n);
    return stood + upper * drawsLeft() < enough;
  };
  bool gave_up = false;  // a round stopped by surelyHopeless
  // The first round: m draws (prob), a pilot of m / 4 (prob-rest) that decides which objects
  // can be at rest and whether `enough` standing draws are within the budget at all.
  const int pilot = options.standing ? std::max(1, (m + 3) / 4) : m;
  while (drawn < budget && !spent() && !gave_up &&
         (drawn == 0 || (options.standing && stood < m && !hopeless()))) {
    int round = pilot;
    if (drawn > 0) {  // expected draws for the rest, at the acceptance so far (at least 1 %)
      const double rate = std::max(0.01, static_cast<double>(stood) / drawn);
      round = static_cast<int>(std::min<double>(std::ceil((m - stood) / rate), drawsLeft()));
    }
    round = std::max(1, std::min(round, budget - drawn));
    // prob-rest draws a round in chunks of at most a pilot, and ends it early once m stand
    // (the samples are the first m that stand either way) or once surelyHopeless.
    const int round_end = drawn + round;
    while (drawn < round_end) {
      round = options.standing ? std::min(pilot, round_end - drawn) : round_end - drawn;
      outcomes.resize(static_cast<std::size_t>(drawn + round));
      analyseDraws(options.standing, drawn, drawn + round);
      if (options.standing && drawn == 0) {
        // Pairs that interpenetrate in every pilot draw as drawn cannot be separated under
        // the fits (one of them is wrong): left out of the condition, as objects at rest in
        // none are (support_graph.h).
        std::map<std::pair<int, int>, int> overlapping;  // pair -> draws it interpenetrates
        for (const SampleOutcome& out : outcomes) {
          if (out.failed) continue;
          ++pilot_analysed;
          for (const auto& pair : out.interpenetrating) ++overlapping[pair];
        }
        for (const auto& [pair, k] : overlapping) {
          if (k == pilot_analysed) inseparable.push_back(pair);  // ascending: a map's order
        }
        std::map<int, int> not_at_rest;  // id -> draws in which it is not at rest
        const std::vector<int> none;
        for (const SampleOutcome& out : outcomes) {
          if (out.failed) continue;
          for (int id : conditionedNotAtRest(out, {none, inseparable})) ++not_at_rest[id];
        }
        for (int id : graph.objects) {
          pilot_at_rest.emplace_back(id, pilot_analysed - not_at_rest[id]);
        }
        if (pilot_analysed > 0) {
          excuse = detail::excuseProbabilities(pilot_at_rest, pilot_analysed,
                                               options.fit_error_prior);
          rescueNeverAtRest(fitted, options, rest_analysis, outcomes, inseparable, budget,
                            enough, &excuse);
        }
      }
      if (options.standing) {
        for (int i = drawn; i < drawn + round; ++i) {
          SampleOutcome& out = outcomes[static_cast<std::size_t>(i)];
          out.excused = detail::excusedObjects(excuse, options.seed, i);
          out.stood_as_drawn =
              !out.failed && conditionedNotAtRest(out, {out.excused, inseparable}).empty();
        }
        parallelDraws(options.threads, drawn, drawn + round, [&](int i) {
          SampleOutcome& out = outcomes[static_cast<std::size_t>(i)];
          finishDraw(fitted, options.seed, rest_analysis, analysis, {out.excused, inseparable},
                     options.max_redraw_rounds, options.separation_draws, i, &out);
        });
        for (int i = drawn; i < drawn + round; ++i) {
          if (spent()) {  // the draws from i on are not used
            round = i - drawn;
            outcomes.resize(static_cast<std::size_t>(i));
            break;
          }
          const SampleOutcome& out = outcomes[static_cast<std::size_t>(i)];
          graph.stood_as_drawn += out.stood_as_drawn ? 1 : 0;
          stood += out.stands ? 1 : 0;
          graph.redraws += static_cast<int>(out.redraws.size());
          graph.repair_analyses += out.rounds;
          analyses += 1.0 + out.rounds;
        }
      }
      drawn += round;
      if (!options.standing || spent() || stood >= m) break;
      if (drawn < round_end && surelyHopeless()) gave_up = true;
      if (gave_up) break;
    }
  }
  graph.drawn = drawn;
  graph.stood = stood;

  // The samples kept: the first m that stand; without enough standing draws (or for the
  // paper's posterior) the paper's draws 0 .. m-1, the unconditioned answer.
  std::vector<int> kept;
  // Nothing to condition on when no object can be at rest (every draw excuses every object).
  int always_excused = 0;
  for (const auto& [id, p] : excuse) always_excused += p >= 1.0 ? 1 : 0;
  const bool some_can_rest = always_excused < static_cast<int>(graph.objects.size());
  graph.conditioned = options.standing && stood >= enough && some_can_rest;
  if (graph.conditioned) {
    bool any_redraw = false;
    for (int i = 0; i < drawn && static_cast<int>(kept.size()) < m; ++i) {
      if (!outcomes[i].stands) continue;
      kept.push_back(i);
      any_redraw = any_redraw || !outcomes[i].redraws.empty();
    }
    graph.sample_draws = kept;
    if (any_redraw) {
      for (int i : kept) graph.sample_redraws.push_back(outcomes[i].redraws);
    }
  } else {
    if (options.standing) {
      outcomes.resize(static_cast<std::size_t>(std::max(drawn, m)));
      analyseDraws(false, 0, m);
    }
    for (int i = 0; i < m; ++i) kept.push_back(i);
  }
  graph.samples = static_cast<int>(kept.size());

  std::map<std::pair<int, int>, int> counts;
  std::string first_problem;
  int failed_draws = 0;
  for (int i = 0; i < drawn; ++i) {
    if (outcomes[i].failed) {
      ++failed_draws;
      if (first_problem.empty()) first_problem = outcomes[i].problem;
    }
  }
  std::vector<SampleOutcome> samples;
  samples.reserve(kept.size());
  for (int i : kept) {
    SampleOutcome& out = outcomes[i];
    if (out.failed) ++graph.failed_samples;
    if (out.lp_failed) ++graph.lp_failures;
    for (const auto& e : out.edges) ++counts[e];
    samples.push_back(std::move(out));
  }
  const int analysed = graph.samples - graph.failed_samples;
  for (const auto& [key, count] : counts) {
    SupportGraphEdge e;
    e.supporter = key.first;
    e.supported = key.second;
    e.count = count;
    e.probability = analysed > 0 ? static_cast<double>(count) / analysed : 0.0;
    graph.edges.push_back(e);
  }
  recordSampleEdges(samples, &graph);
  if (failed_draws > 0) {
    graph.warnings.push_back(std::to_string(failed_draws) + " of " + std::to_string(drawn) +
                             " samples could not be analysed (first: " + first_problem + ")");
  }
  if (graph.lp_failures > 0) {
    graph.warnings.push_back("an equilibrium LP failed in " + std::to_string(graph.lp_failures) +
                             " of " + std::to_string(graph.samples) + " samples");
  }
  if (options.standing && !graph.objects.empty()) {
    std::string never, often;  // objects excused in every draw / in at least half of them
    for (const auto& [id, p] : excuse) {
      if (p >= 1.0) {
        never += (never.empty() ? "" : ", ") + std::to_string(id);
      } else if (p >= 0.5) {
        int k = 0;
        for (const auto& [o, at_rest] : pilot_at_rest) k = o == id ? at_rest : k;
        often += (often.empty() ? "" : ", ") + std::to_string(id) + " (at rest in " +
                 std::to_string(k) + ", excused in " +
                 std::to_string(static_cast<int>(std::lround(100.0 * p))) + " % of the draws)";
      }
    }
    if (!never.empty() && graph.conditioned) {
      graph.warnings.push_back("object(s) " + never + " at rest in none of the first " +
                               std::to_string(pilot) +
                               " draws: left out of the condition that the scene stands");
    }
    if (!inseparable.empty() && graph.conditioned) {
      std::string pairs;
      for (const auto& [a, b] : inseparable) {
        pairs += (pairs.empty() ? "" : ", ") + std::to_string(a) + "-" + std::to_string(b);
      }
      graph.warnings.push_back("object pair(s) " + pairs + " interpenetrate in all of the first " +
                               std::to_string(pilot) +
                               " draws: left out of the condition that the bodies are solid");
    }
    if (!often.empty() && graph.conditioned) {
      graph.warnings.push_back("object(s) " + often + " of the first " + std::to_string(pilot) +
                               " draws: mostly left out of the condition (fit error prior)");
    }
    if (!graph.conditioned) {
      graph.warnings.push_back(
          std::string(!some_can_rest ? "no object is at rest in any of the first " +
                                           std::to_string(pilot) + " draws"
                      : stood == 0 ? "no sampled scene stands (0 of " + std::to_string(drawn) +
                                         " drawn)"
                                   : "only " + std::to_string(stood) + " of " +
                                         std::to_string(drawn) +
                                         " sampled scenes stand, fewer than " +
                                         std::to_string(enough) + " effective samples") +
          ": the probabilities are NOT conditioned on the scene standing (the paper's "
          "unconditioned answer over " +
          std::to_string(graph.samples) + " samples)");
    } else if (stood < m) {  // conditioned on fewer samples than asked for
      graph.warnings.push_back("only " + std::to_string(stood) + " of " + std::to_string(drawn) +
                               " sampled scenes stand (" + std::to_string(m) +
                               " wanted): the probabilities rest on " + std::to_string(stood) +
                               " samples");
    }
  }
  if (graph.objects.empty()) graph.warnings.push_back("the scene has no fitted objects");
  return graph;
}

SupportGraph deterministicSupportGraph(const perception::ProbabilisticScene& scene,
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

}  // namespace cairn::reasoning
