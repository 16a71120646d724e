// cairn report: one self-contained HTML page (three.js inlined, opens offline) showing a scene:
// camera view with the fitted primitives and their spread, 3D view, support graph, per-object
// P(type) and sizes, the removal plan and grasp schedule step by step (cairn/report/scene_report.h).
//
// Input: a labelled cloud (.pcd: loaded, fitted, support graph estimated), a probabilistic scene
// (.json, cairn-probabilistic-scene/1) or a support graph (.json, cairn-support-graph/1); with a
// .json input, --cloud adds the cloud's points. The removal plan and grasp schedule are read
// (--plan, --schedule) or computed as `cairn plan` / `cairn schedule` do.
// Exit codes: 0 the page was written, 2 unusable input (1 is not used).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "cairn/core/error.h"
#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/planner/grasp_scheduler.h"
#include "cairn/planner/planning_scene.h"
#include "cairn/reasoning/removal_planner.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/report/scene_report.h"
#include "command.h"
#include "common.h"

#ifndef CAIRN_VERSION
#define CAIRN_VERSION "unknown"
#endif

namespace cairn::cli {
namespace {

struct ReportArgs {
  std::string input;
  std::string output;
  std::string cloud;     // .pcd with the points of a .json input
  std::string plan;      // removal plan JSON instead of planning
  std::string schedule;  // grasp schedule JSON instead of scheduling
  bool no_plan = false;
  bool no_schedule = false;
  std::string labels = "mosd";
  int target = -1;
  double epsilon = reasoning::RemovalPlannerOptions{}.epsilon;
  int samples = reasoning::SupportGraphOptions{}.samples;
  std::uint64_t seed = 1;
  int threads = 0;
  int iterations = perception::FitterOptions{}.iterations;
  int outline_samples = report::SceneReportOptions{}.outline_samples;
  int max_points = report::SceneReportOptions{}.max_points_3d;
  std::string three_js = report::kDefaultThreeJsPath;
  std::string json;
};

perception::PointCloudScene loadCloud(const std::string& path, const std::string& labels) {
  perception::SceneLoadOptions load;
  load.labels = perception::labelSchemeFromString(labels);
  return perception::loadScene(path, load);
}

template <class T, class Read>
T readDocument(const std::string& path, Read read) {
  const nlohmann::json j = readJsonFile(path);  // its errors name the file
  try {
    return read(j);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

int runReport(const ReportArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  throwInputErrorUnless(args.threads >= 0, "--threads must be >= 0");
  throwInputErrorUnless(args.target != kTableId,
                        "--target 1: the table cannot be retrieved (object ids start at 2)");
  throwInputErrorUnless(!args.no_plan || args.plan.empty(),
                        "--no-plan and --plan exclude each other");
  throwInputErrorUnless(args.schedule.empty() || !args.plan.empty(),
                        "--schedule needs the removal plan it carries out (give --plan)");
  throwInputErrorUnless(!(args.no_schedule && !args.schedule.empty()),
                        "--no-schedule and --schedule exclude each other");
  report::SceneReportOptions options;
  options.outline_samples = args.outline_samples;
  options.max_points_3d = args.max_points;
  options.seed = args.seed;
  options.three_js_path = args.three_js;
  std::string why;
  if (!options.isValid(&why)) throw InputError("report options: " + why);
  report::readThreeJs(args.three_js);  // fail before the long work when three.js is missing

  report::SceneReportInput input;
  input.version = CAIRN_VERSION;
  const std::string ext = std::filesystem::path(args.input).extension().string();
  const bool planning = args.plan.empty() && !args.no_plan;
  if (ext == ".pcd") {
    throwInputErrorUnless(args.cloud.empty(), "--cloud: the input is a cloud already");
    input.cloud = loadCloud(args.input, args.labels);  // the points the page shows
  } else if (!args.cloud.empty()) {
    input.cloud = loadCloud(args.cloud, args.labels);
  }
  // As `cairn plan` does: the default posterior, and a cloud with more objects than the
  // planner takes is refused before it is fitted.
  input.graph = loadSupportGraph(args.input, args.labels, args.iterations, args.samples,
                                 args.seed, args.threads, reasoning::SupportGraphOptions{}.standing,
                                 planning ? reasoning::kMaxStabilityObjects : 0);
  const reasoning::SupportGraph& graph = input.graph;
  for (const auto& w : graph.warnings) std::cerr << "cairn: warning: " << w << "\n";
  throwInputErrorUnless(!graph.objects.empty(), args.input + ": the scene has no (fitted) objects");
  if (args.target >= 0) {
    throwInputErrorUnless(
        std::find(graph.objects.begin(), graph.objects.end(), args.target) != graph.objects.end(),
        "--target " + std::to_string(args.target) +
            ": no such object in the scene (objects: " + idList(graph.objects) + ")");
  }

  if (!args.plan.empty()) {
    input.plan = readDocument<reasoning::RemovalPlan>(args.plan, reasoning::removalPlanFromJson);
  } else if (!args.no_plan) {
    if (graph.sample_edges.empty()) {
      std::cerr << "report: no removal plan (" << args.input
                << " has no per-sample edges; give --plan or a graph written with "
                   "`cairn analyze --with-samples`)\n";
    } else {
      reasoning::RemovalPlannerOptions removal;
      removal.epsilon = args.epsilon;
      if (!removal.isValid(&why)) throw InputError("removal planner options: " + why);
      std::cerr << "report: removal plan\n";
      input.plan =
          reasoning::planRemoval(graph,
                                 args.target < 0 ? reasoning::RemovalTask::clear()
                                                 : reasoning::RemovalTask::retrieve(args.target),
                                 removal);
    }
  }
  if (!args.schedule.empty()) {
    input.schedule = readDocument<planner::GraspSchedule>(args.schedule,
                                                          planner::graspScheduleFromJson);
  } else if (!args.no_schedule && input.plan && !input.plan->steps.empty()) {
    planner::GraspSchedulerOptions scheduling;
    scheduling.seed = args.seed;
    if (!scheduling.isValid(&why)) throw InputError("grasp planner options: " + why);
    std::cerr << "report: grasp schedule\n";
    input.schedule = planner::scheduleGrasps(
        planner::planningSceneFrom(graph.scene, planner::UncertaintyInflation{}), *input.plan,
        scheduling);
  }

  report::SceneReportSummary summary;
  const std::string page = report::buildSceneReport(input, options, &summary);
  writeTextFile(args.output, page);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // With the page on standard output, the table goes to standard error.
  std::ostream& table = args.output == "-" ? std::cerr : std::cout;
  table << "report of " << (graph.scene.source.empty() ? args.input : graph.scene.source)
            << " -> " << args.output << "\n"
            << "  objects    " << summary.objects << "\n"
            << "  edges      " << summary.edges << "\n"
            << "  steps      " << summary.steps << (input.plan ? "" : " (no plan)") << "\n"
            << "  actions    " << summary.actions << (input.schedule ? "" : " (no schedule)")
            << "\n"
            << "  3D points  " << summary.points << (input.cloud ? "" : " (no cloud)") << "\n"
            << "  samples    " << summary.samples << " outlines\n"
            << "  size       " << summary.bytes << " bytes\n"
            << "  time       " << seconds << " s\n";
  if (!args.json.empty()) {
    writeJsonFile(args.json, {{"format", "cairn-report-summary/1"},
                              {"output", args.output},
                              {"objects", summary.objects},
                              {"edges", summary.edges},
                              {"steps", summary.steps},
                              {"actions", summary.actions},
                              {"points", summary.points},
                              {"samples", summary.samples},
                              {"bytes", summary.bytes},
                              {"seconds", seconds}});
  }
  return 0;
}

}  // namespace

void addReportCommand(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "One self-contained HTML page of a scene (opens offline): camera and 3D views with the "
      "fitted primitives and their spread, the support graph, P(type) per object, the removal "
      "plan and grasp schedule step by step. Exit 0: written, 2: bad input.");
  cmd->add_option("input", args->input,
                  "SCENE.pcd (labelled cloud), SCENE.json (cairn-probabilistic-scene/1) or "
                  "GRAPH.json (cairn-support-graph/1)")
      ->required();
  cmd->add_option("-o,--output", args->output, "the HTML page to write (- stdout)")->required();
  cmd->add_option("--cloud", args->cloud, "with a .json input: the .pcd cloud for the views");
  cmd->add_option("--plan", args->plan, "show this removal plan (cairn-removal-plan/1 JSON)");
  cmd->add_option("--schedule", args->schedule,
                  "show this grasp schedule (cairn-grasp-schedule/1 JSON; needs --plan)");
  cmd->add_flag("--no-plan", args->no_plan, "do not plan (no steps)");
  cmd->add_flag("--no-schedule", args->no_schedule, "do not schedule grasps");
  cmd->add_option("--target", args->target, "plan to retrieve this object (default: clear)");
  cmd->add_option("--epsilon", args->epsilon, "per-step risk bound of the removal plan")
      ->capture_default_str();
  cmd->add_option("--labels", args->labels,
                  "label scheme of a .pcd: mosd, plain, or none (segment the raw cloud)")
      ->check(CLI::IsMember({"mosd", "plain", "none"}))
      ->capture_default_str();
  cmd->add_option("-m,--samples", args->samples, "sampled scenes of the support graph")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of fitting, sampling, planning and the outlines")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "worker threads (0: all cores)")
      ->capture_default_str();
  cmd->add_option("--iterations", args->iterations, ".pcd: RANSAC iterations per object")
      ->capture_default_str();
  cmd->add_option("--outline-samples", args->outline_samples,
                  "sampled primitives drawn faint per object")
      ->capture_default_str();
  cmd->add_option("--max-points", args->max_points, "cloud points in the 3D view")
      ->capture_default_str();
  cmd->add_option("--three-js", args->three_js, "three.min.js to inline (Debian's libjs-three)")
      ->capture_default_str();
  cmd->add_option("--json", args->json, "write what the page holds (counts, size, seconds)");
  cmd->callback([args, &runner] { runner = [args] { return runReport(*args); }; });
}

}  // namespace cairn::cli
