#pragma once
/// @file
/// What the offline plan checker found (cairn/checker/plan_checker.h): per removal step the
/// collision, risk, brace and physics verdicts, and the schedule's verdict with its first failing
/// step.
///
/// ## JSON ("cairn-plan-check/1")
/// ```
/// {"format": "cairn-plan-check/1", "source": TEXT, "safe": BOOL,
///  "first_failing_step": K | -1, "first_failure": TEXT,
///  "problems": [TEXT, ...],                       // schedule-level (incomplete, task not done)
///  "options": {"samples": M, "seed": S, "epsilon": E, "physics": BOOL,
///              "physics_samples": N, "physics_epsilon": E,
///              "max_translation_step": M, "max_rotation_step": RAD, "hand_margin": M},
///  "sweep_bound": M, "poses_checked": N,
///  "steps": [{"index": K, "remove": ID, "hand": "left"|"right", "brace": [ID, ...],
///             "released": [ID, ...], "actions": [I, ...],
///             "collision_free": BOOL, "collision": TEXT, "poses_checked": N,
///             "risk": P, "risk_ok": BOOL, "at_risk": [{"object": ID, "p": P}, ...],
///             "risk_unbraced": P, "would_move": [{"object": ID, "p": P}, ...],
///             "brace_needed": BOOL, "brace_present": BOOL,
///             "suggested_brace": ID | -1, "suggested_brace_risk": P,
///             "physics": {"samples": N, "fall_fraction": P, "fallen": [{"object": ID, "p": P}]}
///                        | null,
///             "safe": BOOL, "problems": [TEXT, ...]}, ...],
///  "final_releases": {"objects": [ID, ...], "risk": P, "at_risk": [...], "collision_free": BOOL,
///                     "collision": TEXT, "fall_fraction": P | null},
///  "held_at_end": [ID, ...],
///  "physics_unsettled": N, "physics_collapsed": N,
///  "timing": {"collision_s": T, "risk_s": T, "physics_s": T, "total_s": T}}
/// ```

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cairn/planner/hand_model.h"

namespace cairn::checker {

/// An object with a probability (of losing its motionless state, or of falling).
struct ObjectProbability {
  int object = -1;
  double p = 0.0;  ///< in [0, 1]
};

/// The physics result of one step: over the simulated samples that settled.
struct StepPhysics {
  int samples = 0;             ///< simulated samples counted (those that came to rest)
  double fall_fraction = 0.0;  ///< fraction in which some object moved or turned too much
  std::vector<ObjectProbability> fallen;  ///< per object, most frequent first
};

/// The verdicts of one removal step (cairn/checker/schedule_steps.h defines the steps).
struct StepCheck {
  int index = 0;
  int remove = -1;
  planner::Hand hand = planner::Hand::kLeft;
  std::vector<int> brace;     ///< held while `remove` is lifted
  std::vector<int> released;  ///< let go at the step's start
  std::vector<int> actions;   ///< schedule action indices

  // Paths.
  bool collision_free = true;
  std::string collision;  ///< the first collision (or path problem) of the step's actions
  long poses_checked = 0;

  // Risk (Monte Carlo over the samples, braced objects fixed).
  double risk = 0.0;                       ///< P(some unbraced remaining object loses its state)
  bool risk_ok = true;                     ///< risk <= epsilon
  std::vector<ObjectProbability> at_risk;  ///< with the step's braces, most probable first
  double risk_unbraced = 0.0;              ///< the same without any hold
  std::vector<ObjectProbability> would_move;  ///< without any hold
  bool brace_needed = false;   ///< risk_unbraced > epsilon
  bool brace_present = false;  ///< the step holds a brace
  /// When the step is not safe as braced: the single object whose brace gives the least risk
  /// (-1 when none helps), and that risk.
  int suggested_brace = -1;
  double suggested_brace_risk = 0.0;

  std::optional<StepPhysics> physics;  ///< with physics on

  bool safe = true;
  std::vector<std::string> problems;  ///< why it is not safe, most important first
};

/// The releases after the last removal (objects not held at the end).
struct FinalReleaseCheck {
  std::vector<int> objects;
  double risk = 0.0;
  std::vector<ObjectProbability> at_risk;
  bool collision_free = true;
  std::string collision;
  std::optional<double> fall_fraction;
  bool safe = true;
  std::vector<std::string> problems;
};

/// The checker's verdict on one schedule.
struct PlanCheckReport {
  static constexpr const char* kFormat = "cairn-plan-check/1";

  std::string source;  ///< the scene's source
  // Options as used.
  int samples = 0;  ///< the samples checked (standing: the draws that stood, at most M)
  bool standing = false;  ///< the standing-scene posterior (plan_check_options.h)
  int drawn = 0;          ///< scenes drawn for the samples
  int stood = 0;          ///< of those, the ones that stand (standing only)
  std::uint64_t seed = 0;
  double epsilon = 0.0;
  bool physics = false;
  int physics_samples = 0;
  double physics_epsilon = 0.0;
  double max_translation_step = 0.0;
  double max_rotation_step = 0.0;
  double hand_margin = 0.0;
  /// Upper bound of how far any point of a hand moves between two checked poses, m.
  double sweep_bound = 0.0;

  std::vector<StepCheck> steps;
  FinalReleaseCheck final_releases;
  std::vector<int> held_at_end;
  /// Schedule-level problems: not complete (an unplanned action), the task not achieved, a path
  /// problem outside every step.
  std::vector<std::string> problems;
  /// What the verdict should be read with (e.g. no sampled scene stood: the risks are not
  /// conditioned on the scene standing); they do not make the schedule unsafe.
  std::vector<std::string> warnings;
  int physics_unsettled = 0;  ///< simulated samples that did not come to rest (not counted)
  /// Simulated samples in which something moved farther than physics_collapse_distance while
  /// settling, before any removal (not counted: the observed scene stands, so such a sample
  /// contradicts the observation rather than tests the schedule).
  int physics_collapsed = 0;
  long poses_checked = 0;

  bool safe = false;
  int first_failing_step = -1;  ///< index into `steps`, or -1
  std::string first_failure;    ///< "step 1 (remove 2): ..." or a schedule-level problem

  double collision_time = 0.0;  ///< s
  double risk_time = 0.0;       ///< s
  double physics_time = 0.0;    ///< s
  double total_time = 0.0;      ///< s

  /// The human-readable report: one line per step, then the verdict.
  std::string text() const;
};

/// The JSON form described in the file comment.
nlohmann::json toJson(const PlanCheckReport& report);

}  // namespace cairn::checker
