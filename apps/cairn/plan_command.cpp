// cairn plan: the safe removal order of one scene, and which objects the second hand braces.
//
// Input: a labelled cloud (.pcd: loaded, fitted, support graph estimated), a probabilistic scene
// (.json, cairn-probabilistic-scene/1: support graph estimated) or a support graph with its
// per-sample edges (.json, cairn-support-graph/1 written with `cairn analyze --with-samples`).
// Exit codes: 0 the plan is complete (task achieved, every step safe), 1 no safe plan (the plan
// ends with the least risky unsafe step), 2 unusable input.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/perception/primitive_fitter.h"
#include "cairn/reasoning/equilibrium_model.h"
#include "cairn/reasoning/removal_planner.h"
#include "cairn/reasoning/stability_model.h"
#include "cairn/reasoning/support_edge_model.h"
#include "cairn/reasoning/support_graph.h"
#include "command.h"
#include "common.h"
#include "option_checks.h"

namespace cairn::cli {
namespace {

struct PlanArgs {
  std::string input;
  std::string labels = "mosd";
  int target = -1;  // -1: clear the table
  double epsilon = reasoning::RemovalPlannerOptions{}.epsilon;
  int hands = reasoning::RemovalPlannerOptions{}.hands;
  int samples = reasoning::SupportGraphOptions{}.samples;
  std::string method = defaultPosterior();
  std::uint64_t seed = 1;
  int threads = 0;
  int iterations = perception::FitterOptions{}.iterations;
  std::string model = "support-edges";
  bool verify = false;
  bool allow_carrying = false;
  std::string json;
};

void printPlan(const reasoning::RemovalPlan& plan, const std::string& source,
               const reasoning::RemovalVerification* verified) {
  std::cout << "plan for " << source << ": "
            << (plan.task.kind == reasoning::RemovalTask::Kind::kClear
                    ? std::string("clear the table")
                    : "retrieve object " + std::to_string(plan.task.target))
            << " (" << plan.objects.size() << " objects), hands " << plan.hands << ", epsilon "
            << plan.epsilon << ", m = " << plan.samples << " samples (seed " << plan.seed << "), "
            << plan.model << " model, " << plan.search << " search\n\n";
  std::cout << std::left << std::setw(6) << "step" << std::setw(8) << "remove" << std::setw(8)
            << "brace" << std::setw(8) << "risk";
  if (verified) std::cout << std::setw(10) << "verified";
  std::cout << "why\n";
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const reasoning::RemovalStep& s = plan.steps[k];
    std::ostringstream risk;
    risk << std::fixed << std::setprecision(3) << s.risk;
    std::cout << std::left << std::setw(6) << k + 1 << std::setw(8) << s.remove << std::setw(8)
              << idList(s.brace) << std::setw(8) << risk.str();
    if (verified) {
      std::ostringstream v;
      v << std::fixed << std::setprecision(3) << verified->risk[k];
      std::cout << std::setw(10) << v.str();
    }
    std::cout << s.reason << "\n";
  }
  if (plan.steps.empty()) std::cout << "(no steps)\n";
  std::ostringstream total;
  total << std::fixed << std::setprecision(3) << plan.totalRisk();
  std::cout << "\n"
            << (plan.complete ? "complete: every step is safe (total risk " + total.str() + ")"
                              : "NOT complete: no safe plan; the plan stops at the least risky "
                                "unsafe step")
            << (plan.optimal ? "" : " [search budget exhausted: not proven optimal]") << "\n";
  if (!plan.held_at_end.empty()) {
    std::ostringstream r;
    r << std::fixed << std::setprecision(3) << plan.release_risk;
    std::cout << "still braced at the end: " << idList(plan.held_at_end)
              << " (risk of letting go: " << r.str() << ")\n";
  }
}

int runPlan(const PlanArgs& args) {
  throwInputErrorUnless(args.model == "support-edges" || args.model == "equilibrium",
                        "--model: unknown model \"" + args.model +
                            "\" (support-edges, equilibrium)");
  throwInputErrorUnless(args.threads >= 0, "--threads must be >= 0");
  reasoning::RemovalPlannerOptions options;
  options.hands = args.hands;
  options.epsilon = args.epsilon;
  options.allow_carrying = args.allow_carrying;
  std::string why;
  if (!options.isValid(&why)) throw InputError("planner options: " + why);
  requireTarget(args.target);

  const reasoning::SupportGraph graph =
      loadSupportGraph(args.input, args.labels, args.iterations, args.samples, args.seed,
                       args.threads, standingPosterior(args.method),
                       reasoning::kMaxStabilityObjects);  // the planner's limit
  throwInputErrorUnless(!graph.objects.empty(), args.input + ": the scene has no (fitted) objects");
  const reasoning::RemovalTask task = args.target < 0
                                          ? reasoning::RemovalTask::clear()
                                          : reasoning::RemovalTask::retrieve(args.target);
  if (args.target >= 0) {
    throwInputErrorUnless(
        std::find(graph.objects.begin(), graph.objects.end(), args.target) != graph.objects.end(),
        "--target " + std::to_string(args.target) +
            ": no such object in the scene (objects: " + idList(graph.objects) + ")");
  }
  for (const auto& w : graph.warnings) std::cerr << "cairn: warning: " << w << "\n";

  std::unique_ptr<reasoning::EquilibriumModel> equilibrium;
  auto equilibriumModel = [&]() -> const reasoning::EquilibriumModel& {
    if (!equilibrium) {
      equilibrium = std::make_unique<reasoning::EquilibriumModel>(
          reasoning::equilibriumModelOf(graph, reasoning::EquilibriumOptions{}, args.threads));
    }
    return *equilibrium;
  };
  reasoning::RemovalPlan plan;
  if (args.model == "support-edges") {
    throwInputErrorUnless(!graph.sample_edges.empty(),
                          args.input + ": the support graph has no per-sample edges (write it "
                                       "with `cairn analyze --json OUT --with-samples`)");
    plan = reasoning::planRemoval(graph, task, options);
  } else {
    plan = reasoning::planRemoval(equilibriumModel(), task, options);
    plan.seed = graph.seed;
  }
  std::optional<reasoning::RemovalVerification> verified;
  if (args.verify) verified = reasoning::verifyRemovalPlan(plan, equilibriumModel());
  printPlan(plan, graph.scene.source.empty() ? args.input : graph.scene.source,
            verified ? &*verified : nullptr);
  if (verified) {
    bool same = true;
    for (std::size_t k = 0; k < plan.steps.size(); ++k) {
      same &= std::abs(verified->risk[k] - plan.steps[k].risk) < 1e-9;
    }
    std::cout << (same ? "verified: the equilibrium analysis of every remaining scene agrees\n"
                       : "verification: the equilibrium analysis of the remaining scenes differs "
                         "(see the verified column)\n");
    if (plan.complete && !verified->all_safe) {
      std::cout << "verification: some step exceeds epsilon on re-analysis; plan with "
                   "--model equilibrium\n";
    }
  }
  if (!args.json.empty()) writeJsonFile(args.json, toJson(plan));
  const bool ok = plan.complete && (!verified || verified->all_safe);
  return ok ? 0 : 1;
}

}  // namespace

void addPlanCommand(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Safe removal order of a scene and the objects the second hand must brace. Exit 0: "
      "complete plan, 1: no safe plan (ends with the least risky unsafe step), 2: bad input.");
  cmd->add_option("input", args->input,
                  "SCENE.pcd (labelled cloud), SCENE.json (cairn-probabilistic-scene/1) or "
                  "GRAPH.json (cairn-support-graph/1 with per-sample edges)")
      ->required();
  cmd->add_option("--target", args->target, "retrieve this object (default: clear the table)");
  cmd->add_option("--epsilon", args->epsilon, "per-step risk bound in [0, 1]")
      ->capture_default_str();
  cmd->add_option("--hands", args->hands, "hands: one removes, the others may brace (1: none)")
      ->capture_default_str();
  cmd->add_option("--method", args->method,
                  "posterior of a graph estimated here: prob (the paper's) or prob-rest "
                  "(conditioned on the scene standing)")
      ->check(CLI::IsMember({"prob", "prob-rest"}))
      ->capture_default_str();
  cmd->add_option("-m,--samples", args->samples,
                  "sampled scenes of the support graph (.pcd / scene .json)")
      ->capture_default_str();
  cmd->add_option("--labels", args->labels,
                  "label scheme of a .pcd: mosd, plain, or none (segment the raw cloud)")
      ->check(CLI::IsMember({"mosd", "plain", "none"}))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of fitting and sampling")
      ->check(unsignedInteger())
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "worker threads (0: all cores)")
      ->capture_default_str();
  cmd->add_option("--iterations", args->iterations, ".pcd: RANSAC iterations per object")
      ->capture_default_str();
  cmd->add_option("--model", args->model,
                  "stability model: support-edges (fast, the graph's per-sample edges) or "
                  "equilibrium (the LP on every remaining sampled scene)")
      ->capture_default_str();
  cmd->add_flag("--verify", args->verify,
                "re-run the equilibrium analysis on every remaining sampled scene and show the "
                "verified risks (exit 1 if a step then exceeds epsilon)");
  cmd->add_flag("--allow-carrying", args->allow_carrying,
                "allow bracing an object that rests on the one being removed");
  cmd->add_option("--json", args->json, "write the plan (cairn-removal-plan/1 JSON; - stdout)");
  cmd->callback([args, &runner] { runner = [args] { return runPlan(*args); }; });
}

}  // namespace cairn::cli
