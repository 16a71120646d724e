// cairn analyze: support relations of one scene, deterministic (steq, steq-sp on the classic
// RANSAC result) or probabilistic (the Monte Carlo support graph over the fitted distributions).
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/reasoning/support_graph_io.h"
#include "command.h"
#include "common.h"
#include "option_checks.h"

namespace cairn::cli {
namespace {

struct AnalyzeArgs {
  std::string scene;
  std::string labels = "mosd";
  std::string method = defaultPosterior();
  int samples = reasoning::SupportGraphOptions{}.samples;
  std::uint64_t seed = 1;
  int threads = 0;
  int iterations = perception::FitterOptions{}.iterations;
  double delta = reasoning::ContactOptions{}.delta;
  double friction = reasoning::EquilibriumOptions{}.friction;
  int lp_iterations = reasoning::EquilibriumOptions{}.max_iterations;
  std::string json;
  std::string dot;
  bool with_samples = false;
};

reasoning::SupportAnalysisOptions analysisOptions(const AnalyzeArgs& args) {
  reasoning::SupportAnalysisOptions options;
  options.contact.delta = args.delta;
  options.equilibrium.friction = args.friction;
  options.equilibrium.max_iterations = args.lp_iterations;
  std::string why;
  if (!options.isValid(&why)) throw InputError("support analysis options: " + why);
  return options;
}

perception::ProbabilisticScene loadProbabilisticScene(const AnalyzeArgs& args) {
  const std::string ext = lowerExtension(args.scene);
  if (ext == ".json") {
    const nlohmann::json j = readJsonFile(args.scene);
    perception::ProbabilisticScene scene;
    try {
      scene = perception::probabilisticSceneFromJson(j);
    } catch (const InputError& e) {
      throw InputError(args.scene + ": " + e.what());
    }
    requireFitted(scene, args.scene);
    return scene;
  }
  throwInputErrorUnless(ext == ".pcd", args.scene +
                                           ": expected a .pcd cloud or a .json probabilistic "
                                           "scene");
  return fitPcd(args.scene, args.labels, args.iterations, args.seed, args.threads);
}

std::string name(int id) { return id == kTableId ? "table" : std::to_string(id); }

void printRelation(const reasoning::SupportRelation& r) {
  std::cout << "\nobject  motionless  residual  support polygon\n";
  for (const auto& o : r.objects) {
    std::cout << std::left << std::setw(8) << o.id;
    if (o.fixed) {
      std::cout << "fixed\n";
      continue;
    }
    std::cout << std::setw(12) << (o.motionless_known ? (o.motionless ? "yes" : "no") : "-")
              << std::setw(10) << std::setprecision(3) << (o.motionless_known ? o.residual : 0.0)
              << (r.method == reasoning::SupportMethod::kSupportPolygon
                      ? (o.outside_support_polygon ? "centre outside" : "centre inside")
                      : "")
              << (o.floating ? "  (floating)" : "") << "\n";
  }
}

int runAnalyze(const AnalyzeArgs& args) {
  const bool prob = args.method == "prob" || args.method == "prob-rest";
  const auto method = reasoning::supportMethodFromString(args.method);
  throwInputErrorUnless(prob || method.has_value(),
                        "--method: unknown method \"" + args.method +
                            "\" (steq, steq-sp, prob, prob-rest)");
  requireSamples(args.samples);
  throwInputErrorUnless(args.threads >= 0, "--threads must be >= 0");
  const perception::ProbabilisticScene scene = loadProbabilisticScene(args);
  const auto fitted = std::count_if(scene.objects.begin(), scene.objects.end(),
                                    [](const perception::ObjectDistribution& o) { return o.fit; });

  reasoning::SupportGraph graph;
  reasoning::SupportRelation relation;
  if (prob) {
    reasoning::SupportGraphOptions options;
    options.samples = args.samples;
    options.seed = args.seed;
    options.threads = args.threads;
    options.standing = standingPosterior(args.method);
    options.analysis = analysisOptions(args);
    graph = estimateSupportGraphWithProgress(scene, options);
    // No sample analysed: the graph would claim "no support edges" about a scene nothing was
    // learnt of (as steq and plan, this is unusable input).
    throwInputErrorUnless(graph.samples == 0 || graph.failed_samples < graph.samples, [&] {
      return args.scene + ": none of the m = " + std::to_string(graph.samples) +
             " sampled scenes could be analysed" +
             (graph.warnings.empty() ? std::string() : " (" + graph.warnings.front() + ")");
    });
  } else {
    reasoning::SupportAnalysisOptions options = analysisOptions(args);
    options.method = *method;
    graph = reasoning::deterministicSupportGraph(scene, options, &relation);
  }

  std::cout << "scene " << (scene.source.empty() ? args.scene : scene.source) << ": " << fitted
            << " objects, method " << args.method;
  if (prob)
    std::cout << " (" << toString(graph.method) << " on m = " << graph.samples << " samples, seed "
              << graph.seed << ")";
  if (prob && graph.standing)
    std::cout << "\nstanding: " << graph.stood << " of " << graph.drawn << " drawn scenes stand, "
              << graph.stood_as_drawn << " as drawn, the others after " << graph.redraws
              << " object redraws in " << graph.repair_analyses << " analyses (acceptance " << std::fixed << std::setprecision(3) << graph.acceptance()
              << ", effective samples " << std::setprecision(1) << graph.effectiveSampleSize()
              << (graph.conditioned ? "" : "; NOT conditioned: too few drawn scenes stand") << ")";
  std::cout.unsetf(std::ios::fixed);
  std::cout << "\n\n"
            << std::left << std::setw(12) << "supporter" << std::setw(12) << "supported"
            << "P\n";
  for (const auto& e : graph.edges) {
    std::cout << std::left << std::setw(12) << name(e.supporter) << std::setw(12)
              << name(e.supported) << std::fixed << std::setprecision(3) << e.probability << "\n";
  }
  std::cout.unsetf(std::ios::fixed);
  if (graph.edges.empty()) std::cout << "(no support edges)\n";
  if (!prob) printRelation(relation);
  for (const auto& w : graph.warnings) std::cerr << "cairn: warning: " << w << "\n";
  if (!args.json.empty()) writeJsonFile(args.json, toJson(graph, args.with_samples));
  if (!args.dot.empty()) writeTextFile(args.dot, reasoning::toDot(graph));
  return 0;
}

}  // namespace

void addAnalyzeCommand(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "analyze",
      "Support relations of one scene: steq / steq-sp on the classic RANSAC result, or the "
      "probabilistic support graph over the fitted distributions: prob (the paper's, "
      "P(SUPP | cloud)) or prob-rest (conditioned on the scene standing, P(SUPP | cloud, at "
      "rest)).");
  cmd->add_option("scene", args->scene,
                  "SCENE.pcd (labelled cloud) or SCENE.json "
                  "(cairn-probabilistic-scene/1)")
      ->required();
  cmd->add_option("--method", args->method, "steq, steq-sp, prob or prob-rest")
      ->capture_default_str();
  cmd->add_option("-m,--samples", args->samples, "prob: number of sampled scenes")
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
  cmd->add_option("--delta", args->delta, "contact distance threshold, m")->capture_default_str();
  cmd->add_option("--friction", args->friction, "friction coefficient")->capture_default_str();
  cmd->add_option("--lp-iterations", args->lp_iterations,
                  "iteration limit of each equilibrium LP (0: CLP's default; 1 makes the LPs "
                  "fail, to see how failures are reported)")
      ->capture_default_str();
  cmd->add_option("--json", args->json, "write the graph (cairn-support-graph/1 JSON; - stdout)");
  cmd->add_flag("--with-samples", args->with_samples, "--json: include every sample's edges");
  cmd->add_option("--dot", args->dot, "write the graph as Graphviz DOT (- stdout)");
  cmd->callback([args, &runner] { runner = [args] { return runAnalyze(*args); }; });
}

}  // namespace cairn::cli
