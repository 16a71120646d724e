#pragma once
/// @file
/// The paper's evaluation of support hypotheses against ground truth (defined exactly as in
/// shared/datasets/mosd/README.md):
///  - binarize P(SUPP(A,B)) > 0.5; precision = |GT ∩ Hyp| / |Hyp|, recall = |GT ∩ Hyp| / |GT|,
///    F1 their harmonic mean, micro-averaged over the edges of all scenes of a set;
///  - Brier score = mean over all candidate ordered pairs (A, B), A in objects ∪ {table},
///    B in objects, A ≠ B, of (P_hyp − P_gt)²; a deterministic method's P is 0 or 1;
///  - reported over all pairs and without the table's pairs (A ≠ table);
///  - expected calibration error over 10 equal-width probability bins (all pairs).

#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cairn/eval/support_ground_truth.h"
#include "cairn/reasoning/support_probabilities.h"

namespace cairn::eval {

/// Accumulated counts of one set of pairs; add scenes, then read the scores.
class SupportScore {
 public:
  /// Adds one candidate pair with hypothesis probability p and ground truth.
  void addPair(double p, bool truth);
  /// Adds every other score's counts.
  void merge(const SupportScore& other);

  double precision() const;  ///< 0 when nothing was hypothesized
  double recall() const;     ///< 0 when the ground truth has no edge
  double f1() const;
  double brier() const;      ///< 0 when there are no pairs
  double ece() const;        ///< expected calibration error, 10 bins
  long pairs() const { return pairs_; }
  long truthEdges() const { return truth_; }
  long hypothesisEdges() const { return hyp_; }
  long truePositives() const { return tp_; }

  /// {"precision", "recall", "f1", "brier", "ece", "pairs", "edges", "hypothesis_edges", "tp"}
  nlohmann::json toJson() const;

 private:
  static constexpr int kBins = 10;
  long pairs_ = 0, truth_ = 0, hyp_ = 0, tp_ = 0;
  double squared_error_ = 0.0;
  std::array<long, kBins> bin_count_{};
  std::array<double, kBins> bin_p_{};
  std::array<double, kBins> bin_truth_{};
};

/// Scores of one scene: all pairs and without the table's pairs.
struct SceneScore {
  SupportScore all;
  SupportScore no_table;
  int unknown_ids = 0;  ///< hypothesis pairs naming objects that the truth does not know (ignored)
};

/// Scores one scene's hypothesis against its truth over the candidate pairs defined above.
SceneScore scoreScene(const SceneSupportTruth& truth,
                      const reasoning::SupportProbabilities& hypothesis);

}  // namespace cairn::eval
