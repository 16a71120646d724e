// cairn schedule: what the two hands do, in order, to carry out the removal plan of a scene.
//
// Input: a labelled cloud (.pcd: loaded, fitted, support graph estimated), a probabilistic scene
// (.json, cairn-probabilistic-scene/1: support graph estimated) or a support graph with its
// per-sample edges (.json, cairn-support-graph/1). The removal plan is made with the support-edge
// model (as `cairn plan`), or read with --plan. Then the grasp planner schedules it.
// Exit codes: 0 every step planned and the removal plan complete, 1 some step could not be
// planned (the reason is printed) or the removal plan has no safe way, 2 unusable input.
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/perception/primitive_fitter.h"
#include "cairn/planner/grasp_scheduler.h"
#include "cairn/planner/planning_scene.h"
#include "cairn/reasoning/removal_plan_objects.h"
#include "cairn/reasoning/removal_planner.h"
#include "cairn/reasoning/stability_model.h"
#include "cairn/reasoning/support_graph.h"
#include "command.h"
#include "common.h"
#include "option_checks.h"

namespace cairn::cli {
namespace {

struct ScheduleArgs {
  std::string input;
  std::string labels = "mosd";
  int target = -1;  // -1: clear the table
  std::uint64_t seed = 1;
  std::string json;
  std::string plan;  // removal plan JSON to use instead of planning
  double epsilon = reasoning::RemovalPlannerOptions{}.epsilon;
  int samples = reasoning::SupportGraphOptions{}.samples;
  std::string method = defaultPosterior();
  int threads = 0;
  int iterations = perception::FitterOptions{}.iterations;
  std::string planner = planner::MotionPlannerOptions{}.planner;
  double time_budget = planner::MotionPlannerOptions{}.time_budget;
  long iteration_budget = planner::MotionPlannerOptions{}.iteration_budget;
  double sigma = planner::UncertaintyInflation{}.sigma_multiplier;
};

void printSchedule(const planner::GraspSchedule& s, const reasoning::RemovalPlan& plan) {
  std::cout << "grasp schedule for " << s.source << ": "
            << (plan.task.kind == reasoning::RemovalTask::Kind::kClear
                    ? std::string("clear the table")
                    : "retrieve object " + std::to_string(plan.task.target))
            << ", " << s.steps_total << " removal steps, planner " << s.planner << ", seed "
            << s.seed << "\n\n";
  std::cout << std::left << std::setw(6) << "step" << std::setw(7) << "hand" << std::setw(9)
            << "action" << std::setw(8) << "object" << std::setw(7) << "grasp" << std::setw(11)
            << "waypoints" << std::setw(10) << "path [m]" << std::setw(10) << "time [ms]"
            << "success\n";
  for (const planner::GraspAction& a : s.actions) {
    std::ostringstream len, ms, p;
    len << std::fixed << std::setprecision(3) << a.path_length;
    ms << std::fixed << std::setprecision(2) << a.planning_time * 1e3;
    p << std::fixed << std::setprecision(3) << a.expected_success;
    std::cout << std::left << std::setw(6) << a.step + 1 << std::setw(7) << toString(a.hand)
              << std::setw(9) << toString(a.kind) << std::setw(8) << a.object_id << std::setw(7)
              << (a.planned ? toString(a.grasp) : "-") << std::setw(11)
              << (a.planned ? std::to_string(a.path.size()) : "-") << std::setw(10)
              << (a.planned ? len.str() : "-") << std::setw(10) << ms.str() << p.str() << "\n";
    if (!a.planned) {
      std::cout << "      NOT PLANNED (" << toString(a.failure) << "): " << a.reason << "\n";
    }
  }
  std::ostringstream total;
  total << std::fixed << std::setprecision(1) << s.planning_time * 1e3;
  std::cout << "\n"
            << (s.complete ? "complete: every step planned"
                           : "NOT complete: " + std::to_string(s.steps_planned) + " of " +
                                 std::to_string(s.steps_total) + " steps planned")
            << " in " << total.str() << " ms\n";
  if (!s.held_at_end.empty())
    std::cout << "still braced at the end: " << idList(s.held_at_end) << "\n";
  if (!plan.complete) {
    std::cout << "note: the removal plan is not complete (it ends with an unsafe step)\n";
  }
}

int runSchedule(const ScheduleArgs& args) {
  throwInputErrorUnless(args.threads >= 0, "--threads must be >= 0");
  requireTarget(args.target);
  planner::GraspSchedulerOptions options;
  options.seed = args.seed;
  options.motion.planner = args.planner;
  options.motion.time_budget = args.time_budget;
  options.motion.iteration_budget = args.iteration_budget;
  std::string why;
  if (!options.isValid(&why)) throw InputError("grasp planner options: " + why);
  planner::UncertaintyInflation inflation;
  inflation.sigma_multiplier = args.sigma;
  if (!inflation.isValid(&why)) throw InputError("--sigma: " + why);

  const reasoning::SupportGraph graph =
      loadSupportGraph(args.input, args.labels, args.iterations, args.samples, args.seed,
                       args.threads, standingPosterior(args.method),
                       reasoning::kMaxStabilityObjects);  // the planner's limit
  for (const auto& w : graph.warnings) std::cerr << "cairn: warning: " << w << "\n";
  throwInputErrorUnless(!graph.objects.empty(), args.input + ": the scene has no (fitted) objects");
  if (args.target >= 0) {
    throwInputErrorUnless(
        std::find(graph.objects.begin(), graph.objects.end(), args.target) != graph.objects.end(),
        "--target " + std::to_string(args.target) +
            ": no such object in the scene (objects: " + idList(graph.objects) + ")");
  }
  const planner::PlanningScene scene = planner::planningSceneFrom(graph.scene, inflation);
  for (int id : scene.unmodelled) {
    std::cerr << "cairn: warning: object " << id
              << " was not fitted: the grasp planner cannot see it\n";
  }

  reasoning::RemovalPlan plan;
  if (!args.plan.empty()) {
    try {
      plan = reasoning::removalPlanFromJson(readJsonFile(args.plan));
      reasoning::checkPlanObjects(plan, graph.objects);
    } catch (const InputError& e) {
      throw InputError(args.plan + ": " + e.what());
    }
  } else {
    throwInputErrorUnless(!graph.sample_edges.empty(),
                          args.input + ": the support graph has no per-sample edges (write it "
                                       "with `cairn analyze --json OUT --with-samples`)");
    reasoning::RemovalPlannerOptions removal;
    removal.hands = 2;
    removal.epsilon = args.epsilon;
    if (!removal.isValid(&why)) throw InputError("removal planner options: " + why);
    const reasoning::RemovalTask task = args.target < 0
                                            ? reasoning::RemovalTask::clear()
                                            : reasoning::RemovalTask::retrieve(args.target);
    plan = reasoning::planRemoval(graph, task, removal);
    throwInputErrorUnless(!plan.steps.empty(),
                          args.input + ": the removal planner found nothing to do");
  }
  const planner::GraspSchedule schedule = planner::scheduleGrasps(scene, plan, options);
  printSchedule(schedule, plan);
  if (!args.json.empty()) writeJsonFile(args.json, toJson(schedule));
  return schedule.complete && plan.complete ? 0 : 1;
}

}  // namespace

void addScheduleCommand(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<ScheduleArgs>();
  CLI::App* cmd = app.add_subcommand(
      "schedule",
      "Grasp schedule of a scene's removal plan for a two-handed robot (OMPL + FCL). Exit 0: "
      "every step planned, 1: some step cannot be planned or no safe removal plan, 2: bad input.");
  cmd->add_option("input", args->input,
                  "SCENE.pcd (labelled cloud), SCENE.json (cairn-probabilistic-scene/1) or "
                  "GRAPH.json (cairn-support-graph/1 with per-sample edges)")
      ->required();
  cmd->add_option("--target", args->target, "retrieve this object (default: clear the table)");
  cmd->add_option("--labels", args->labels,
                  "label scheme of a .pcd: mosd, plain, or none (segment the raw cloud)")
      ->check(CLI::IsMember({"mosd", "plain", "none"}))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of fitting, sampling and motion planning")
      ->check(unsignedInteger())
      ->capture_default_str();
  cmd->add_option("--json", args->json,
                  "write the schedule (cairn-grasp-schedule/1 JSON; - stdout)");
  cmd->add_option("--plan", args->plan,
                  "use this removal plan (cairn-removal-plan/1 JSON) instead of planning one");
  cmd->add_option("--epsilon", args->epsilon, "per-step risk bound of the removal plan")
      ->capture_default_str();
  cmd->add_option("--method", args->method,
                  "posterior of a graph estimated here: prob (the paper's) or prob-rest "
                  "(conditioned on the scene standing)")
      ->check(CLI::IsMember({"prob", "prob-rest"}))
      ->capture_default_str();
  cmd->add_option("-m,--samples", args->samples,
                  "sampled scenes of the support graph (.pcd / scene .json)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "worker threads (0: all cores)")
      ->capture_default_str();
  cmd->add_option("--iterations", args->iterations, ".pcd: RANSAC iterations per object")
      ->capture_default_str();
  cmd->add_option("--planner", args->planner, "OMPL planner by name")->capture_default_str();
  cmd->add_option("--time-budget", args->time_budget, "seconds per motion query")
      ->capture_default_str();
  cmd->add_option("--iteration-budget", args->iteration_budget, "planner iterations per query")
      ->capture_default_str();
  cmd->add_option("--sigma", args->sigma,
                  "objects are inflated by this many standard deviations of their position")
      ->capture_default_str();
  cmd->callback([args, &runner] { runner = [args] { return runSchedule(*args); }; });
}

}  // namespace cairn::cli
