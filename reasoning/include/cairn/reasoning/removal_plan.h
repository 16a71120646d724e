#pragma once
/// @file
/// A removal plan: the order in which a robot takes objects off the table and which objects its
/// other hand holds still (braces) while it does so. Produced by the removal planner
/// (cairn/reasoning/removal_planner.h); read by the DDS component, the grasp planner and the plan
/// checker. Plain values; versioned JSON form "cairn-removal-plan/1" (see below).
///
/// ## Execution model (what a step means)
/// The plan is executed step by step. Step k names the object `remove` taken off by one hand and
/// the objects `brace` held still by the other hand(s) while it is taken off. A brace is kept
/// after its step (the robot keeps holding) until a later step no longer lists it: at the start of
/// that step the robot lets go of it (`release`) before it grasps the new braces and removes the
/// next object. An object that is braced and then removed is lifted by the hand that held it (no
/// release). `held_at_end` lists the objects still braced after the last step (a retrieval can end
/// holding an object that would fall if released).
///
/// At every moment at most `hands` objects are in hand: the removed object plus at most
/// `hands - 1` braces.
///
/// ## Risk
/// `risk` is the probability, estimated over the plan's `samples` sampled scenes, that some object
/// still on the table and not braced loses its motionless state during the step (while releasing
/// the old braces or while removing `remove`), treating braced objects and the table as fixed
/// bodies. Objects already not motionless before the step in a sample are not counted again.
/// `safe` is `risk <= epsilon`.
///
/// ## JSON
/// ```
/// {"format": "cairn-removal-plan/1",
///  "task": {"kind": "clear"} | {"kind": "retrieve", "target": ID},
///  "objects": [ID, ...], "epsilon": E, "hands": N, "samples": M, "seed": S,
///  "model": "support-edges" | "equilibrium", "search": "exact" | "best-first", "optimal": BOOL,
///  "steps": [{"remove": ID, "brace": [ID, ...], "release": [ID, ...], "risk": P, "safe": BOOL,
///             "reason": TEXT, "would_move": [ID, ...], "would_move_probability": [P, ...],
///             "at_risk": [ID, ...], "at_risk_probability": [P, ...]}, ...],
///  "complete": BOOL, "held_at_end": [ID, ...], "release_risk": P}
/// ```
/// Readers require "format", "task", "steps" (each with "remove", "brace", "risk", "safe") and
/// "complete"; every other field is optional and defaults as in the structs below.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cairn/core/json.h"
#include "cairn/core/primitive.h"

namespace cairn::reasoning {
using cairn::toJson;    // core's overloads stay visible beside this library's
using cairn::toString;  // core's overloads stay visible beside this library's

/// What the plan achieves.
struct RemovalTask {
  /// Clear the table (remove every object) or retrieve one object (remove only what must go
  /// first, then the target).
  enum class Kind { kClear, kRetrieve };

  Kind kind = Kind::kClear;
  int target = -1;  ///< object id of the object to retrieve (kRetrieve only; -1 otherwise)

  /// The clear-the-table task.
  static RemovalTask clear() { return {}; }
  /// The retrieve-object-`id` task.
  static RemovalTask retrieve(int id) { return {Kind::kRetrieve, id}; }
};

/// "clear" or "retrieve".
const char* toString(RemovalTask::Kind kind);

/// One step of a removal plan (see the file comment for the execution model).
struct RemovalStep {
  int remove = -1;           ///< id of the object taken off the table in this step
  std::vector<int> brace;    ///< ids held still while `remove` is taken off (ascending)
  std::vector<int> release;  ///< ids held since an earlier step and let go at this step's start
  double risk = 0.0;         ///< probability in [0, 1] that an unbraced object loses its state
  bool safe = true;          ///< risk <= the plan's epsilon
  std::string reason;        ///< human-readable why: what would move, what the brace prevents
  /// Objects that would lose their motionless state if this step were done without any brace
  /// (and without the holds carried over from earlier steps), most probable first.
  std::vector<int> would_move;
  std::vector<double> would_move_probability;  ///< parallel to would_move, each in (0, 1]
  /// Objects that may lose their motionless state in this step as planned (with its braces),
  /// most probable first; empty when risk is 0.
  std::vector<int> at_risk;
  std::vector<double> at_risk_probability;  ///< parallel to at_risk, each in (0, 1]
};

/// A removal plan for one scene (see the file comment).
struct RemovalPlan {
  static constexpr const char* kFormat = "cairn-removal-plan/1";

  RemovalTask task;
  std::vector<int> objects;        ///< ids of the scene's objects the plan was made for
  std::vector<RemovalStep> steps;  ///< in execution order
  /// The task is achieved and every step is safe. When false the steps are the safe prefix
  /// followed by one unsafe step (the least risky way on), or empty when nothing can be done.
  bool complete = false;
  std::vector<int> held_at_end;  ///< ids still braced after the last step
  /// Probability that letting go of `held_at_end` after the last step makes an object on the
  /// table lose its motionless state (0 when nothing is held).
  double release_risk = 0.0;
  double epsilon = 0.1;                 ///< per-step risk bound the plan was made with
  int hands = 2;                        ///< hands available (one removes, hands - 1 may brace)
  int samples = 0;                      ///< number of sampled scenes the risks are estimated over
  std::uint64_t seed = 0;               ///< seed the samples were drawn with (0 when unknown)
  std::string model = "support-edges";  ///< stability model: "support-edges" or "equilibrium"
  std::string search = "exact";         ///< "exact" or "best-first"
  /// The search proved the plan optimal (fewest steps, then least total risk); false when the
  /// best-first budget ran out first.
  bool optimal = true;

  /// Sum of the steps' risks.
  double totalRisk() const;
  /// The largest step risk (0 for an empty plan).
  double maxRisk() const;
};

/// The JSON form described in the file comment.
nlohmann::json toJson(const RemovalPlan& plan);
/// Reads the JSON form.
/// @throws InputError naming the field when the document is not a "cairn-removal-plan/1" plan,
///         a required field is missing or has the wrong type, a risk or probability is outside
///         [0, 1], epsilon is outside [0, 1], hands < 1, a step braces more than hands - 1
///         objects or braces the object it removes, or a retrieval has no target.
RemovalPlan removalPlanFromJson(const nlohmann::json& j);

}  // namespace cairn::reasoning
