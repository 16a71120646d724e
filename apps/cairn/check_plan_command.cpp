// cairn check-plan: re-checks a grasp schedule against its scene, independently of how it was
// made (cairn/checker/plan_checker.h): every path densely with FCL, every removal's risk under its
// braces by Monte Carlo over the scene distribution, a brace wherever one is needed, and with
// --physics the removals simulated in Bullet on sampled scenes.
//
// Inputs: --scene (a labelled cloud .pcd, fitted as `cairn schedule` fits it; a support graph
// .json, cairn-support-graph/1; or a probabilistic scene .json, cairn-probabilistic-scene/1) with
// --schedule (cairn-grasp-schedule/1, as written by `cairn schedule --json`), or --log (a
// cairn-recording/1 file of `cairn record`: its latest grasp schedule and the support graph of
// the same scene sequence).
// Exit codes: 0 the schedule is safe, 1 it is not (the first failing step and why are printed),
// 2 unusable input (unreadable, truncated or tampered files, a schedule of another scene).
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "cairn/checker/plan_checker.h"
#include "cairn/checker/schedule_plan_match.h"
#include "cairn/core/error.h"
#include "cairn/core/json_read.h"
#include "cairn/perception/primitive_fitter.h"
#include "cairn/pipeline/pipeline.h"
#include "cairn/reasoning/support_graph_io.h"
#include "cairn/recording/recorded_inputs.h"
#include "cairn/recording/recording_file.h"
#include "command.h"
#include "common.h"
#include "option_checks.h"

namespace cairn::cli {
namespace {

struct CheckPlanArgs {
  std::string scene;
  std::string schedule;
  std::string log;
  std::int64_t scene_seq = -1;  // --log: check the schedule of this scene sequence
  bool physics = false;
  int samples = checker::PlanCheckOptions{}.samples;
  std::string method;  // empty: the posterior the input was planned with (see --method)
  int physics_samples = -1;
  std::uint64_t seed = checker::PlanCheckOptions{}.seed;
  double epsilon = checker::PlanCheckOptions{}.epsilon;
  double physics_epsilon = -1.0;
  int threads = 0;
  double step_mm = checker::CollisionCheckOptions{}.max_translation_step * 1e3;
  double step_deg = 2.0;
  double hand_margin_mm = 0.0;
  double sigma = planner::UncertaintyInflation{}.sigma_multiplier;
  // .pcd scenes: fitted as `cairn schedule` fits them.
  std::int64_t fit_seed = -1;  // -1: the schedule's seed (what `cairn schedule --seed` used)
  int iterations = perception::FitterOptions{}.iterations;
  std::string json;
  bool quiet = false;
};

/// The probabilistic scene of --scene (a .pcd fitted as `cairn schedule` fits it).
/// `graph_standing`: set to the graph's posterior when the scene comes from a support graph.
perception::ProbabilisticScene loadCheckScene(const CheckPlanArgs& args,
                                              std::uint64_t schedule_seed,
                                              std::optional<bool>* graph_standing) {
  pipeline::PipelineOptions options;
  options.fit.iterations = args.iterations;
  options.fit.seed = args.fit_seed >= 0 ? static_cast<std::uint64_t>(args.fit_seed) : schedule_seed;
  options.fit.threads = args.threads;
  const std::string ext = lowerExtension(args.scene);
  if (ext == ".json") {
    const nlohmann::json j = readJsonFile(args.scene);
    const std::string format = j.is_object() ? j.value("format", std::string()) : std::string();
    if (format == reasoning::SupportGraph::kFormat) {
      try {
        reasoning::SupportGraph graph = reasoning::supportGraphFromJson(j);
        *graph_standing = graph.standing;
        return std::move(graph.scene);
      } catch (const InputError& e) {
        throw InputError(args.scene + ": " + e.what());
      } catch (const nlohmann::json::exception& e) {
        throw InputError(args.scene + ": " + e.what());
      }
    }
  } else if (ext == ".pcd") {
    std::cerr << "check-plan: fitting " << args.scene << "\n";
  }
  return pipeline::loadProbabilisticScene(args.scene, options);
}

planner::GraspSchedule loadSchedule(const std::string& path) {
  const nlohmann::json j = readJsonFile(path);
  try {
    return planner::graspScheduleFromJson(j);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": " + e.what());
  }
}

int runCheckPlan(const CheckPlanArgs& args) {
  const bool files = !args.scene.empty() || !args.schedule.empty();
  throwInputErrorUnless(files != !args.log.empty(),
                        "give either --scene and --schedule, or --log (not both)");
  throwInputErrorUnless(args.scene_seq >= -1, "--scene-seq must be >= 0");
  throwInputErrorUnless(args.fit_seed >= -1, "--fit-seed must be >= 0");
  throwInputErrorUnless(args.scene_seq < 0 || !args.log.empty(), "--scene-seq needs --log");
  if (files) {
    throwInputErrorUnless(!args.scene.empty(), "--schedule needs --scene");
    throwInputErrorUnless(!args.schedule.empty(), "--scene needs --schedule");
  }

  requireSamples(args.samples);
  checker::PlanCheckOptions options;
  options.samples = args.samples;
  options.seed = args.seed;
  options.epsilon = args.epsilon;
  options.threads = args.threads;
  options.physics = args.physics;
  options.physics_samples = args.physics_samples;
  options.physics_epsilon = args.physics_epsilon;
  options.collision.max_translation_step = args.step_mm * 1e-3;
  options.collision.max_rotation_step = args.step_deg * 3.14159265358979323846 / 180.0;
  options.collision.hand_margin = args.hand_margin_mm * 1e-3;
  options.collision.inflation.sigma_multiplier = args.sigma;
  std::string why;
  if (!options.isValid(&why)) throw InputError("plan check options: " + why);

  perception::ProbabilisticScene scene;
  planner::GraspSchedule schedule;
  nlohmann::json input;
  if (files) {
    schedule = loadSchedule(args.schedule);
    std::optional<bool> graph_standing;
    scene = loadCheckScene(args, schedule.seed, &graph_standing);
    // The posterior the schedule was planned on: the graph's, else the default.
    options.standing = args.method.empty()
                           ? graph_standing.value_or(reasoning::SupportGraphOptions{}.standing)
                           : standingPosterior(args.method);
    input = {{"scene", args.scene}, {"schedule", args.schedule}};
  } else {
    const recording::Recording rec = recording::readRecording(args.log);
    std::optional<std::uint64_t> seq;
    if (args.scene_seq >= 0) seq = static_cast<std::uint64_t>(args.scene_seq);
    // The components plan on the paper's posterior (perception_component.h).
    options.standing = !args.method.empty() && standingPosterior(args.method);
    recording::RecordedCheckInputs in;
    try {
      in = recording::checkInputsFromRecording(rec, seq, {}, options.collision.inflation);
      if (in.plan) checker::requireScheduleOfPlan(in.schedule, *in.plan);
    } catch (const InputError& e) {
      throw InputError(args.log + ": " + e.what());
    }
    std::cerr << "check-plan: " << args.log << ": " << rec.samples.size() << " samples ("
              << in.graphs << " graphs, " << in.plans << " plans, " << in.schedules
              << " schedules); checking the schedule of scene sequence " << in.scene_seq << "\n";
    scene = std::move(in.graph.scene);
    schedule = std::move(in.schedule);
    input = {{"log", args.log}, {"scene_seq", in.scene_seq}};
  }

  std::unique_ptr<Progress> bar;
  std::string stage;
  if (!args.quiet) {
    options.progress = [&](const char* s, int done, int total) {
      if (stage != s) {
        if (bar) bar->done();
        stage = s;
        if (stage == "physics") {
          bar = std::make_unique<Progress>("check-plan: physics", total);
        } else {
          bar.reset();
          std::cerr << "check-plan: "
                    << (stage == "paths" ? "checking paths (dense FCL)"
                                         : "risk on " + std::to_string(options.samples) +
                                               " sampled scenes")
                    << "\n";
        }
      }
      if (bar && done > 0) bar->step();
      (void)total;
    };
  }
  const checker::PlanCheckReport report = checker::checkPlan(scene, schedule, options);
  if (bar) bar->done();
  std::cout << report.text();
  if (!args.json.empty()) {
    nlohmann::json j = checker::toJson(report);
    j["input"] = input;
    writeJsonFile(args.json, j);
  }
  return report.safe ? 0 : 1;
}

}  // namespace

void addCheckPlanCommand(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<CheckPlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "check-plan",
      "Re-check a grasp schedule against its scene: dense FCL path checks, Monte Carlo removal "
      "risk under the braces, braces where needed, optionally Bullet. Exit 0: safe, 1: unsafe "
      "(first failing step and why), 2: bad input.");
  cmd->add_option("--scene", args->scene,
                  "SCENE.pcd (labelled cloud, fitted as `cairn schedule` does), GRAPH.json "
                  "(cairn-support-graph/1) or SCENE.json (cairn-probabilistic-scene/1)");
  cmd->add_option("--schedule", args->schedule,
                  "SCHEDULE.json (cairn-grasp-schedule/1, from `cairn schedule --json`)");
  cmd->add_option("--log", args->log,
                  "a recording of `cairn record` (cairn-recording/1): checks its latest grasp "
                  "schedule against the support graph of the same scene sequence");
  cmd->add_option("--scene-seq", args->scene_seq,
                  "--log: check the latest schedule of this scene sequence");
  cmd->add_flag("--physics", args->physics, "also simulate the removals in Bullet (slow)");
  cmd->add_option("-m,--samples", args->samples, "M: sampled scenes for risk and physics")
      ->capture_default_str();
  cmd->add_option("--method", args->method,
                  "posterior of the samples: prob (the paper's) or prob-rest (the draws that "
                  "stand); default: a support graph's own, " +
                      defaultPosterior() +
                      " for another --scene, prob for --log (the components')")
      ->check(CLI::IsMember({"prob", "prob-rest"}));
  cmd->add_option("--physics-samples", args->physics_samples,
                  "samples simulated in Bullet (-1: M)")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of the scene samples")
      ->check(unsignedInteger())
      ->capture_default_str();
  cmd->add_option("--epsilon", args->epsilon, "per-step risk bound")->capture_default_str();
  cmd->add_option("--physics-epsilon", args->physics_epsilon,
                  "per-step bound of the fraction of simulated samples in which something falls "
                  "(-1: epsilon)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "worker threads (0: all cores; results do not "
                                              "depend on it)")
      ->capture_default_str();
  cmd->add_option("--step-mm", args->step_mm,
                  "largest TCP translation between two checked poses, mm")
      ->capture_default_str();
  cmd->add_option("--step-deg", args->step_deg,
                  "largest rotation between two checked poses, degrees")
      ->capture_default_str();
  cmd->add_option("--hand-margin-mm", args->hand_margin_mm,
                  "grow the moving hand by this much on every side, mm")
      ->capture_default_str();
  cmd->add_option("--sigma", args->sigma,
                  "objects are inflated by this many standard deviations of their position")
      ->capture_default_str();
  cmd->add_option("--fit-seed", args->fit_seed,
                  ".pcd: RANSAC seed (default: the schedule's seed, as `cairn schedule --seed`)");
  cmd->add_option("--iterations", args->iterations, ".pcd: RANSAC iterations per object")
      ->capture_default_str();
  cmd->add_option("--json", args->json, "write the report (cairn-plan-check/1 JSON; - stdout)");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress on stderr");
  cmd->callback([args, &runner] { runner = [args] { return runCheckPlan(*args); }; });
}

}  // namespace cairn::cli
