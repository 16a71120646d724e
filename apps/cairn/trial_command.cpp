// cairn trial: clearing trials in closed loop against the true world (cairn/eval/clearing_trial.h):
// each `cairn synth` scene of --dataset is rendered, perceived and planned by every policy, the
// step executed in Bullet, scored, and the loop goes on from the new world.
// Exit codes: 0 no step of cairn's policy (prob) collapsed, 1 some did, 2 unusable input.
#include <iostream>
#include <memory>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/eval/clearing_trial.h"
#include "cairn/eval/trial_report.h"
#include "command.h"
#include "common.h"

namespace cairn::cli {
namespace {

struct TrialArgs {
  std::string dataset;
  std::string policies = "prob,steq-sp,steq,height,random,oracle";
  int hands = 0;  // 0: prob with 2 and with 1 hand, the other planners with 2
  std::string task = "clear";
  std::string labels = "mosd";
  // The posterior of prob's graph: conditioned on the scene standing (the pipeline's default),
  // which with 2 hands clears 70 of the 72 hard, hard 2, clutter and clutter 2 scenes against
  // 67 with the paper's (docs/trials.md, "Collapses of the third round").
  std::string method = "prob-rest";
  int samples = reasoning::SupportGraphOptions{}.samples;
  int iterations = perception::FitterOptions{}.iterations;
  double epsilon = reasoning::RemovalPlannerOptions{}.epsilon;
  std::uint64_t seed = 1;
  int threads = 0;
  int max_scenes = 0;
  std::string json;
  bool quiet = false;
  bool fresh = false;                // fit every object at every step (no re-perception)
  std::string removal = "take-out";  // or "lift"
};

std::vector<eval::PolicyRun> policyRuns(const TrialArgs& args) {
  throwInputErrorUnless(args.hands >= 0 && args.hands <= 2, "--hands must be 1 or 2");
  std::vector<eval::PolicyRun> runs;
  std::stringstream in(args.policies);
  std::string name;
  while (std::getline(in, name, ',')) {
    eval::TrialPolicy p;
    try {
      p = eval::trialPolicyFromString(name);
    } catch (const InputError& e) {
      throw InputError(std::string("--policies: ") + e.what());
    }
    if (!eval::plans(p)) {
      runs.push_back({p, 1});
    } else if (args.hands > 0) {
      runs.push_back({p, args.hands});
    } else {
      runs.push_back({p, 2});
      if (p == eval::TrialPolicy::kProb) runs.push_back({p, 1});
    }
  }
  throwInputErrorUnless(!runs.empty(), "--policies: no policy given");
  return runs;
}

int runTrial(const TrialArgs& args) {
  const std::vector<eval::PolicyRun> runs = policyRuns(args);
  eval::TrialOptions options;
  options.task = args.task == "retrieve" ? reasoning::RemovalTask::Kind::kRetrieve
                                         : reasoning::RemovalTask::Kind::kClear;
  options.labels = perception::labelSchemeFromString(args.labels);
  options.pipeline =
      pipelineOptions(args.labels, args.iterations, args.samples, args.seed, args.threads);
  options.pipeline.plan.epsilon = args.epsilon;
  options.pipeline.graph.standing = standingPosterior(args.method);
  options.seed = args.seed;
  options.reuse_fits = !args.fresh;
  options.removal.kind = args.removal == "lift" ? eval::RemovalMotion::Kind::kLift
                                                : eval::RemovalMotion::Kind::kTakeOut;
  std::string why;
  if (!options.isValid(&why)) throw InputError("trial options: " + why);
  throwInputErrorUnless(args.max_scenes >= 0, "--scenes must be >= 0");

  std::vector<eval::TrialScene> scenes = eval::loadTrialScenes(args.dataset);
  if (args.max_scenes > 0 && static_cast<int>(scenes.size()) > args.max_scenes) {
    scenes.resize(static_cast<std::size_t>(args.max_scenes));
  }
  std::vector<eval::SceneTrial> trials;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    trials.push_back(eval::runSceneTrial(scenes[i], static_cast<int>(i), runs, options));
    if (!args.quiet) {
      std::cerr << "trial: " << i + 1 << "/" << scenes.size() << " " << scenes[i].name << " ("
                << scenes[i].scene_W.objects.size() << " objects):";
      for (const eval::SceneRun& r : trials.back().runs) {
        std::cerr << " " << r.run.key() << " "
                  << (r.completedNoCollapse() ? "ok"
                      : r.collapses() > 0     ? "collapse"
                                              : r.end);
      }
      std::cerr << "\n";
    }
  }
  const std::vector<eval::PolicySummary> summaries = eval::summarize(trials, runs);
  std::cout << args.dataset << ": " << scenes.size() << " scenes, task " << args.task << ", labels "
            << args.labels << ", posterior " << args.method << ", removal " << args.removal
            << ", m = " << args.samples << ", epsilon " << args.epsilon << ", seed "
            << args.seed << "\n\n"
            << eval::trialTable(summaries, trials);
  if (!args.json.empty()) {
    nlohmann::json j = eval::toJson(summaries, trials, options);
    j["dataset"] = args.dataset;
    j["settings"] = {{"samples", args.samples},
                     {"posterior", args.method},
                     {"iterations", args.iterations},
                     {"epsilon", args.epsilon},
                     {"seed", args.seed},
                     {"removal", args.removal},
                     {"reperception", !args.fresh},
                     {"execution",
                      args.removal == "lift"
                          ? "braces fixed, removed object lifted 10 cm straight up at 0.1 m/s "
                            "(kinematic, friction drags), then taken out, simulated to rest; "
                            "braces released, simulated to rest"
                          : "braces fixed, removed object taken out at once (no lift), "
                            "simulated to rest; braces released, simulated to rest"}};
    writeJsonFile(args.json, j);
  }
  for (const eval::PolicySummary& s : summaries) {
    if (s.run.policy == eval::TrialPolicy::kProb && s.collapses > 0) return 1;
  }
  return 0;
}

}  // namespace

void addTrialCommand(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<TrialArgs>();
  CLI::App* cmd = app.add_subcommand(
      "trial",
      "Clearing trials against the true world: every `cairn synth` scene of DIR is rendered "
      "(Kinect noise), perceived, planned by each policy, the step executed in Bullet (braces "
      "held, removed object taken out), scored (a step that moves anything > 1 cm or 5 deg is a "
      "collapse), and the loop goes on from the new world. Exit 0: prob never collapsed, 1: it "
      "did, 2: bad input.");
  cmd->add_option("--dataset", args->dataset, "DIR as written by `cairn synth` (NAME.json)")
      ->required();
  cmd->add_option("--policies", args->policies,
                  "comma-separated: prob, steq-sp, steq, height, random, oracle")
      ->capture_default_str();
  cmd->add_option("--hands", args->hands,
                  "hands of the planning policies (0: prob with 2 and 1, the others 2)")
      ->capture_default_str();
  cmd->add_option("--task", args->task, "clear the table, or retrieve a supporting object")
      ->check(CLI::IsMember({"clear", "retrieve"}))
      ->capture_default_str();
  cmd->add_option("--labels", args->labels,
                  "mosd: the renderer's labels; none: the segmenter (matched to the true objects)")
      ->check(CLI::IsMember({"mosd", "none"}))
      ->capture_default_str();
  cmd->add_option("--method", args->method,
                  "posterior of prob's support graph: prob (the paper's) or prob-rest "
                  "(conditioned on the scene standing)")
      ->check(CLI::IsMember({"prob", "prob-rest"}))
      ->capture_default_str();
  cmd->add_option("-m,--samples", args->samples, "sampled scenes of prob's support graph")
      ->capture_default_str();
  cmd->add_option("--iterations", args->iterations, "RANSAC iterations per object")
      ->capture_default_str();
  cmd->add_option("--epsilon", args->epsilon, "per-step risk bound of the planners")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of noise, fitting, sampling, random, target")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads,
                  "worker threads (0: all cores; results do not "
                  "depend on it)")
      ->capture_default_str();
  cmd->add_option("--scenes", args->max_scenes, "only the first N scenes (0: all)")
      ->capture_default_str();
  cmd->add_option("--json", args->json, "write the results (cairn-trials/1 JSON; - stdout)");
  cmd->add_option("--removal", args->removal,
                  "take-out: the removed object leaves at once (as the ground truth by removal); "
                  "lift: lifted 10 cm straight up as the grasp schedule's lift (friction drags "
                  "its neighbours), then taken out")
      ->check(CLI::IsMember({"take-out", "lift"}))
      ->capture_default_str();
  cmd->add_flag("--fresh", args->fresh,
               "fit every object at every step (default: re-perception keeps the fits of "
               "objects whose points did not change)");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress on stderr");
  cmd->callback([args, &runner] { runner = [args] { return runTrial(*args); }; });
}

}  // namespace cairn::cli
