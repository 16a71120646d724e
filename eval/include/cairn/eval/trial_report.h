#pragma once
/// @file
/// The figures of clearing trials (cairn/eval/clearing_trial.h) per policy, hands and task, as a
/// table and as JSON "cairn-trials/1":
/// ```
/// {"format": "cairn-trials/1", "task": "clear", "labels": "mosd", "settings": {...},
///  "results": [{"policy": "prob", "hands": 2, "task": "clear", "scenes": N,
///               "completed_no_collapse": K, "completed_no_collapse_pct": P, "collapses": C,
///               "collapses_per_100_removals": X, "removals": R, "disturbed": D, "refusals": F,
///               "refused_unsafe": U, "overconfident": O, "braces": B, "steps": S,
///               "perception_ms_per_step": T, "planning_ms_per_step": T}, ...],
///  "scenes": {NAME: {"category": C, "objects": N, "target": ID, "runs": {"prob/2": {"done": B,
///             "end": E, "collapses": C, "steps": [{"remove": ID, "brace": [...], "refused": B,
///             "claimed_safe": B, "risk": P, "disturbed": [...], "fell_off": [...],
///             "causes": [...], "reason": TEXT}, ...]}, ...}}, ...}}
/// ```
/// "refused_unsafe" counts refusals although the oracle found a safe step (over-caution).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cairn/core/json.h"
#include "cairn/eval/clearing_trial.h"

namespace cairn::eval {
using cairn::toJson;  // core's overloads stay visible beside this library's

/// Totals of one policy run over scenes.
struct PolicySummary {
  PolicyRun run;
  int scenes = 0;
  int completed_no_collapse = 0;
  int collapses = 0;
  int removals = 0;
  int disturbed = 0;
  int refusals = 0;
  int refused_unsafe = 0;  ///< over-caution
  int overconfident = 0;
  int braces = 0;
  int steps = 0;
  double perception_seconds = 0.0;  ///< summed over steps
  double planning_seconds = 0.0;
  int kept_fits = 0;  ///< summed over steps: fits kept by re-perception
  int fitted = 0;     ///< summed over steps: objects fitted
  /// Summed over steps: of the objects fitted, those completed from the fitter's memory.
  int recompleted_fits = 0;
  double completedPercent() const;
  double collapsesPer100Removals() const;
};

/// Sums the scenes per policy run (in the order of `runs`). Scenes without a target (retrieve)
/// are left out.
std::vector<PolicySummary> summarize(const std::vector<SceneTrial>& scenes,
                                     const std::vector<PolicyRun>& runs);

/// The human table of `summaries` and, per failed scene, the first collapse or refusal.
std::string trialTable(const std::vector<PolicySummary>& summaries,
                       const std::vector<SceneTrial>& scenes);

/// The JSON form of the file comment (without "settings": the caller adds what it ran with).
nlohmann::json toJson(const std::vector<PolicySummary>& summaries,
                      const std::vector<SceneTrial>& scenes, const TrialOptions& options);

}  // namespace cairn::eval
