#pragma once
/// @file
/// The probabilistic support graph: a Monte Carlo estimate of P(SUPP(A, B)).
///
/// Two posteriors (SupportGraphOptions::standing):
///  - "prob", the paper's: m concrete scenes are sampled from the probabilistic scene (draw i
///    uses Rng(splitSeed(seed, i)), so the result does not depend on the number of threads and
///    any sample's scene can be regenerated); each is analysed deterministically (by default
///    with steq-sp, support_analysis.h); P(SUPP(A, B)) = (samples with the edge) / (samples
///    analysed). This is P(SUPP | cloud).
///  - "prob-rest", conditioned on the scene standing: P(SUPP | cloud, at rest). The scenes are
///    drawn with the objects' reach alternatives (a face hidden up to a surface reaches it with
///    prior probability PrimitiveDistribution::kReachPrior, standing_draw.h), and a scene in which
///    some object is not at rest (standing.h) contradicts the observation. The condition is applied
///    object by object (per-object rejection): in draw d, every object that is not at rest is
///    redrawn from its own distribution, together with the objects whose footprint across gravity
///    overlaps it (what may carry it or lean on it), each on a stream of its own (standing_draw.h;
///    up to `separation_draws` times per round while one of them interpenetrates another,
///    standing.h); the scene is analysed again, and so on for at most `max_redraw_rounds` rounds; a
///    draw whose objects all come to rest is a sample, one whose objects do not is rejected. Where
///    each object's rest is decided by its own draw (an object floats because its own hidden extent
///    falls short) each object ends as a draw of P(x_o | o at rest), and the posterior is P(x | at
///    rest) = prod_o P(x_o | o at rest) (exact but for which neighbours a round redraws, which
///    depends on their draws), at one analysis per round, where rejecting whole scenes needs 1 /
///    prod_o P(o at rest) draws (almost none of a 16-object scene's draws stand as drawn). Where
///    one object's rest depends on another's draw it is an approximation: the redrawn neighbours
///    are not weighted by how easily their loads rest (docs/probabilistic-scene.md). With
///    `max_redraw_rounds` = 0 it is rejection of whole draws. The graph's samples are the first m
///    draws that stand, each of weight 1/m; draws are made in rounds (a pilot of m/4 first, then
///    sized by the acceptance so far; each in chunks of at most m/4) until m stand, `max_draws` are
///    spent, the draws' analyses reach `max_analyses` (when set), or the acceptance so far (within
///    a round: its Wilson upper bound) says the budget cannot give `min_effective_samples`. A draw
///    and its rounds are analysed for the at-rest verdicts only
///    (SupportAnalysisOptions::rest_only), a draw that stands once more in full for its edges.
///    Every draw's outcome depends on its index alone: the graph is reproducible by seed and
///    independent of the thread count. Objects at rest in none of the pilot's draws as drawn cannot
///    be at rest under the model at all (a fit that contradicts the observation by itself): the
///    condition leaves out their rest (with a warning; they stay solid) unless the pilot's draws
///    repaired on trial bring them to rest; pairs that interpenetrate in every pilot draw are left
///    out; with `fit_error_prior` > 0 each draw leaves out each object with a probability that
///    falls smoothly with its share of rest in the pilot (docs/probabilistic-scene.md). When fewer
///    than m draws stand the graph has fewer samples and a warning; when fewer than
///    `min_effective_samples` stand (or no object can be at rest) it warns and gives the
///    unconditioned answer, the paper's, over draws 0 .. m-1 (`conditioned` false).
/// The per-sample edge sets are kept (the removal planner reasons over them), flat, as indices
/// into the graph's edge list (sample_edge_sets.h).

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "cairn/perception/probabilistic_scene.h"
#include "cairn/reasoning/sample_edge_sets.h"
#include "cairn/reasoning/standing_draw.h"
#include "cairn/reasoning/support_analysis.h"
#include "cairn/reasoning/support_probabilities.h"

namespace cairn::reasoning {

/// Options of estimateSupportGraph.
struct SupportGraphOptions {
  /// m, the number of sampled scenes. 200 keeps the binomial standard error of every
  /// probability below 0.036 (sqrt(0.25 / 200)) at a few tens of milliseconds per scene.
  int samples = 200;
  /// Seed of the sample streams (sample i uses splitSeed(seed, i)).
  std::uint64_t seed = 1;
  /// Worker threads; 0 uses all cores. The result does not depend on it.
  int threads = 0;
  /// The deterministic analysis of each sample.
  SupportMethod method = SupportMethod::kSupportPolygon;
  /// Contact / equilibrium / polygon settings of each sample's analysis; its `method` is
  /// replaced by `method` above, `report_motionless` is turned off,
  /// `equilibrium.verdicts_only` on (the samples keep only their edges) and `check_rest` set to
  /// `standing`.
  SupportAnalysisOptions analysis;
  /// Called after each sample with (samples done, m), from the worker threads one call at a
  /// time; may be empty; must not throw.
  std::function<void(int done, int total)> progress;
  /// The standing-scene posterior ("prob-rest", see the file comment) instead of the paper's.
  /// The default, chosen by measurement on mOSD and the synthetic sets (README, Evaluation).
  bool standing = true;
  /// Standing posterior: the most scenes drawn, as a multiple of `samples` (>= 1).
  double max_draws = 2.0;
  /// Standing posterior: the most analyses of the draws (each draw's own and its redraw
  /// rounds'), as a multiple of `samples`; 0: no limit but max_draws. Draws are used in index
  /// order until their analyses reach it (the last one used may pass it), so the cost is
  /// bounded where few draws come to rest (piles) whatever the rounds; the samples are then the
  /// draws that stood among those used. Off by default: it costs the clearing trials on
  /// clutter (docs/probabilistic-scene.md).
  double max_analyses = 0.0;
  /// Standing posterior: the most rounds of redrawing the objects not at rest in one draw
  /// (0: whole draws are rejected). Each round costs one analysis of the draw.
  int max_redraw_rounds = 8;
  /// Standing posterior: within one redraw round, the most draws of the redrawn objects while
  /// one of them interpenetrates another object (standing.h; each costs the redrawn objects'
  /// contact detection, not an analysis); 1: one draw per round. It changes how many draws come
  /// to rest within `max_redraw_rounds`, not what a standing draw is.
  int separation_draws = 4;
  /// Standing posterior: fewer draws that stand than this (capped at `samples`) are too few for
  /// an estimate (25: a binomial standard error of at most 0.1); the graph then warns and gives
  /// the unconditioned answer.
  int min_effective_samples = 25;
  /// Standing posterior: the prior probability eps that an object's fit cannot be at rest
  /// whatever its draw (a wrong primitive or extent), so that its rest says nothing about its
  /// draw: each draw excuses object o from the condition with probability
  /// eps / (eps + (1 - eps) r_o), r_o its share of the pilot's draws in which it is at rest as
  /// drawn (docs/probabilistic-scene.md). In [0, 0.5]; 0 excuses exactly the objects at rest in
  /// none of the pilot's draws, in every draw: the default, since the share of rest does not
  /// tell a wrong fit from a right one that rests in a narrow part of its distribution (as
  /// measured, docs/probabilistic-scene.md).
  double fit_error_prior = 0.0;

  /// True if every field is usable; otherwise false with the reason in *why (if not null).
  bool isValid(std::string* why) const;
};

/// One edge of the graph.
struct SupportGraphEdge {
  int supporter = kTableId;  ///< A: kTableId or an object id
  int supported = 2;         ///< B: an object id
  double probability = 0.0;  ///< P(SUPP(A, B)) in [0, 1]
  int count = 0;             ///< samples with the edge
};

/// The estimate, with what is needed to reproduce it.
struct SupportGraph {
  static constexpr const char* kFormat = "cairn-support-graph/1";

  /// The probabilistic scene the samples were drawn from (a copy).
  perception::ProbabilisticScene scene;
  /// Ids of the objects the graph is about (the fitted objects), ascending.
  std::vector<int> objects;
  /// True for the Monte Carlo estimate; false for a deterministic analysis of one concrete
  /// scene (probabilities 0 or 1, `samples` = 1, see deterministicSupportGraph).
  bool probabilistic = true;
  SupportMethod method = SupportMethod::kSupportPolygon;  ///< analysis of each sample
  /// Samples kept (m; standing: the draws that stood, at most the m asked for).
  int samples = 0;
  std::uint64_t seed = 0;  ///< seed of the sample streams
  /// The standing-scene posterior ("prob-rest"): the draws include the reach alternatives.
  bool standing = false;
  /// The probabilities are conditioned on the scene standing (false for "prob", and for
  /// "prob-rest" when no draw stood).
  bool conditioned = false;
  int drawn = 0;  ///< scenes drawn (prob: = samples)
  int stood = 0;  ///< of those, the ones that stand, after redrawing (prob: 0, not decided)
  /// Standing posterior: of the draws, the ones that stand as drawn (no redraw needed).
  int stood_as_drawn = 0;
  /// Standing posterior: object redraws made in all draws (each round's redraws are analysed
  /// once: `repair_analyses` analyses besides the `drawn` ones).
  int redraws = 0;
  int repair_analyses = 0;
  /// Per sample i, the draw it is (sample i is draw sample_draws[i], standing_draw.h); empty
  /// when sample i is draw i.
  std::vector<int> sample_draws;
  /// Per sample i, its redrawn objects (ascending ids, standing_draw.h); empty altogether when
  /// no sample has one.
  std::vector<std::vector<ObjectRedraw>> sample_redraws;
  int failed_samples = 0;  ///< samples that could not be analysed (left out of P)
  int lp_failures = 0;     ///< samples in which some LP failed (still counted)
  /// Edges with count > 0, sorted by (supporter, supported).
  std::vector<SupportGraphEdge> edges;
  /// Per sample i (0 .. samples-1): its edges, as ascending indices into `edges` (so in
  /// (supporter, supported) order). A failed sample has none. Empty altogether (no samples
  /// recorded) for a graph read from JSON without samples.
  SampleEdgeSets sample_edges;
  std::vector<std::string> warnings;

  /// P(SUPP(a, b)); 0 for absent pairs.
  double probability(int a, int b) const;
  /// The edges as probabilities (for the evaluation, cairn/eval/support_metrics.h).
  SupportProbabilities probabilities() const;
  /// Sample i's edges as (supporter, supported) pairs, sorted. @pre i < sample_edges.size()
  /// and sample_edges.edgeBound() <= edges.size() (checked: std::logic_error).
  std::vector<std::pair<int, int>> sampleEdgePairs(std::size_t i) const;
  /// Sets sample_edges from per-sample (supporter, supported) pairs (any order; each a set).
  /// @throws InputError when a pair is not among `edges` or repeats within a sample.
  void setSampleEdges(const std::vector<std::vector<std::pair<int, int>>>& per_sample);
  /// Regenerates sample i's concrete scene (probabilistic graphs only).
  /// @throws InputError if i is out of range or the graph is not probabilistic.
  Scene sampleScene(int i) const;
  /// The draw index of sample i (see sample_draws).
  int drawOf(int i) const { return sample_draws.empty() ? i : sample_draws[i]; }
  /// Sample i's redrawn objects (empty when none).
  const std::vector<ObjectRedraw>& redrawsOf(int i) const;
  /// stood / drawn, the share of the draws that stand (0 when nothing was drawn).
  double acceptance() const { return drawn > 0 ? static_cast<double>(stood) / drawn : 0.0; }
  /// Weight of each sample in the probabilities: 1 / (samples analysed) for every sample that
  /// was analysed, 0 for a failed one; they sum to one (empty when nothing was analysed).
  std::vector<double> sampleWeights() const;
  /// Kish effective sample size (sum w)^2 / sum w^2 of sampleWeights().
  double effectiveSampleSize() const;
  /// "prob", "prob-rest", or the deterministic method's name.
  std::string methodName() const;
};

/// The Monte Carlo estimate (see the file comment).
/// @throws InputError for invalid options or an unusable table / gravity of the scene.
SupportGraph estimateSupportGraph(const perception::ProbabilisticScene& scene,
                                  const SupportGraphOptions& options = {});

/// A deterministic baseline as a graph: `options.method` on scene.bestScene() (the classic
/// RANSAC result), probabilities 0 or 1. `relation`, when given, receives the analysis.
/// @throws InputError as analyzeSupport.
SupportGraph deterministicSupportGraph(const perception::ProbabilisticScene& scene,
                                       const SupportAnalysisOptions& options,
                                       SupportRelation* relation = nullptr);

}  // namespace cairn::reasoning
