#pragma once
/// @file
/// The removal planner: in which order to take the objects off the table, and which object the
/// second hand must hold still (brace) meanwhile, so that nothing else moves.
///
/// Input: a StabilityModel of the scene over m sampled scenes (cairn/reasoning/stability_model.h;
/// from the probabilistic support graph's per-sample edges or from the sampled scenes' static
/// equilibrium) and a task: clear the table, or retrieve one object.
///
/// A step takes object r off the table while the braces B (|B| <= hands - 1) are held; its risk
/// is the probability over the samples that an object still on the table and not braced loses its
/// motionless state (the execution model, including braces kept from step to step and released
/// later, is in cairn/reasoning/removal_plan.h). A step is safe when its risk <= epsilon.
///
/// Objective: the plan with the fewest steps, then the least total risk, all of whose steps are
/// safe (remaining ties: fewer objects expected to move, fewer braces). When there is none, the
/// plan achieving the task with the fewest unsafe steps (then the least unsafe risk, the fewest
/// objects expected to move in them, the fewest steps, the unsafe step as late as possible, the
/// least total risk) is cut after its first unsafe step: the safe prefix and the least risky way
/// on, marked unsafe with the reason; `complete` is false then.
///
/// Search. Objects that cannot affect each other (StabilityModel::independentGroups) are planned
/// separately and their plans concatenated (clear) or only the target's group is planned
/// (retrieve). Per group an A* search over states (objects still on the table, objects held)
/// with the admissible heuristic "objects still to remove" (clear) or "target still there"
/// (retrieve) and the cost order above; ties go to the deeper state. Groups of at most
/// `exact_max_objects` objects are searched to the end (exact). Larger groups get a budget of
/// `best_first_budget` step evaluations; when it runs out before a goal is reached, the plan is
/// completed greedily (least risky safe step first) from the best open state, and
/// `RemovalPlan::optimal` is false. A goal reached within the budget is optimal either way.
///
/// Braces considered for a step: none; and, when removing the object without a brace has a
/// positive risk, every set of at most hands - 1 objects drawn from those that would lose their
/// state without a brace (in some sample) and those already held — bracing any other object
/// changes nothing in the support-edge model. At most `max_brace_candidates` of them, the most
/// likely to move first. An object resting on the removed one (StabilityModel::restingOn) is not
/// braced unless `allow_carrying`: holding it while its support is pulled out would mean carrying
/// it, not bracing it (the paper's brace keeps an object on its support from tipping).

#include <cstdint>
#include <string>
#include <vector>

#include "cairn/reasoning/removal_plan.h"
#include "cairn/reasoning/stability_model.h"
#include "cairn/reasoning/support_graph.h"

namespace cairn::reasoning {

/// Options of planRemoval.
struct RemovalPlannerOptions {
  /// Hands: one removes, the other hands - 1 may brace (2: one brace; 1: no brace). >= 1.
  int hands = 2;
  /// Per-step risk bound in [0, 1]: a step is safe when its risk <= epsilon.
  double epsilon = 0.1;
  /// Groups of independent objects up to this size are searched exactly (no budget). In
  /// [1, 64]. At 10 objects and two hands the worst case is about 10^4 states.
  int exact_max_objects = 10;
  /// Step evaluations per group allowed to the best-first search of a group larger than
  /// exact_max_objects (an evaluation costs about 1-5 us with the support-edge model at
  /// m = 1000, so the default bounds a group at roughly 0.1-0.3 s). >= 1.
  long best_first_budget = 60000;
  /// The most brace candidates considered per step (>= 1).
  int max_brace_candidates = 8;
  /// Allow bracing an object that rests on the object being removed (the brace then carries it).
  bool allow_carrying = false;

  /// True when every field is in range; otherwise false with the reason in *why (if not null).
  bool isValid(std::string* why) const;
};

/// Counters of one planRemoval call.
struct RemovalPlannerStats {
  int groups = 0;                 ///< independent groups planned
  int largest_group = 0;          ///< objects in the largest planned group
  long expansions = 0;            ///< search states expanded
  long step_evaluations = 0;      ///< (state, removal, braces) risks evaluated
  long stability_queries = 0;     ///< distinct (present, fixed) queries sent to the model
  bool budget_exhausted = false;  ///< some group ran out of budget (plan not proven optimal)
};

/// Plans the task on the model (see the file comment). The plan's `seed` is 0 (set it when
/// known); `samples` is the model's sample count; `model` its name.
/// @throws InputError when the options are invalid, or the retrieve target is the table, or an
///         id the model does not know.
RemovalPlan planRemoval(const StabilityModel& model, const RemovalTask& task,
                        const RemovalPlannerOptions& options = {},
                        RemovalPlannerStats* stats = nullptr);

/// Plans on the support graph's per-sample edges (supportEdgeModelOf,
/// cairn/reasoning/support_edge_model.h); the plan's `seed` is the graph's.
/// @throws InputError as supportEdgeModelOf and planRemoval above.
RemovalPlan planRemoval(const SupportGraph& graph, const RemovalTask& task,
                        const RemovalPlannerOptions& options = {},
                        RemovalPlannerStats* stats = nullptr);

/// The risks of a plan's steps recomputed on a model, step by step from the full scene.
struct RemovalVerification {
  std::vector<double> risk;               ///< per step, recomputed
  std::vector<std::vector<int>> at_risk;  ///< per step, objects that may move (ids, ascending)
  std::vector<std::vector<int>> release;  ///< per step, objects let go at its start
  bool achieves_task = false;  ///< every object removed (clear) / the target removed (retrieve)
  /// Every step's recomputed risk <= the plan's epsilon.
  bool all_safe = false;
};

/// Re-runs the analysis of every step of `plan` on `model` (a fresh view of all objects, no
/// grouping): risk, objects at risk, releases.
/// @throws InputError when the plan names an object the model does not know, removes an object
///         twice, braces an object that is not on the table or more than hands - 1 objects.
RemovalVerification verifyRemovalPlan(const RemovalPlan& plan, const StabilityModel& model);

}  // namespace cairn::reasoning
