// cairn eval: the paper's evaluation (precision, recall, F1, Brier, ECE) of the support methods
// over every scene of a ground-truth file. With --segment, the clouds' labels are ignored: each
// cloud is segmented (loadScene with labels none), the support analysis runs on the segments, and
// each segment stands for the ground-truth object it overlaps most (segmentation_matching.h,
// support_mapping.h), so the table compares with the one on labelled input.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/eval/segmentation_matching.h"
#include "cairn/eval/support_ground_truth.h"
#include "cairn/eval/support_mapping.h"
#include "cairn/eval/support_metrics.h"
#include "cairn/perception/pcd_io.h"
#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/perception/segmentation.h"
#include "cairn/pipeline/pipeline.h"
#include "cairn/reasoning/support_analysis.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/report/eval_page.h"
#include "command.h"
#include "common.h"
#include "option_checks.h"

namespace cairn::cli {
namespace {

struct EvalArgs {
  std::string dataset;
  std::string gt;
  std::vector<std::string> methods{"all"};
  std::vector<std::string> scenes;
  int samples = reasoning::SupportGraphOptions{}.samples;
  std::uint64_t seed = 1;
  int iterations = perception::FitterOptions{}.iterations;
  std::string json;
  bool segment = false;            // segment the clouds instead of using their labels
  std::string segmenter = "lccp";  // lccp or euclidean (with --segment)
  double min_fraction = 0.1;       // over/under-segmentation share (with --segment)
  std::string html;                // --html: the evaluation as a page
};

const std::vector<std::string> kAllMethods = {"steq", "steq-sp", "prob", "prob-rest"};

// The standing-scene posterior's draws over the evaluated scenes (prob-rest).
struct StandingTally {
  int scenes = 0;
  int none_stood = 0;  // scenes answered unconditioned
  long long drawn = 0, stood = 0, stood_as_drawn = 0, redraws = 0, repair_analyses = 0;
  double min_ess = -1.0, sum_acceptance = 0.0;
  std::string none_names;
  void add(const std::string& name, const reasoning::SupportGraph& g) {
    ++scenes;
    drawn += g.drawn;
    stood += g.stood;
    stood_as_drawn += g.stood_as_drawn;
    redraws += g.redraws;
    repair_analyses += g.repair_analyses;
    sum_acceptance += g.acceptance();
    const double ess = g.effectiveSampleSize();
    if (g.conditioned && (min_ess < 0.0 || ess < min_ess)) min_ess = ess;
    if (!g.conditioned) {
      ++none_stood;
      none_names += (none_names.empty() ? "" : ", ") + name;
    }
  }
};

// Scores of one method: overall and per category, each with and without the table's pairs.
struct MethodScores {
  eval::SceneScore all;
  std::map<std::string, eval::SceneScore> categories;
  void add(const std::string& category, const eval::SceneScore& s) {
    for (eval::SceneScore* t : {&all, &categories[category]}) {
      t->all.merge(s.all);
      t->no_table.merge(s.no_table);
      t->unknown_ids += s.unknown_ids;
    }
  }
};

nlohmann::json scoreJson(const eval::SceneScore& s) {
  return {{"all", s.all.toJson()}, {"no_table", s.no_table.toJson()}};
}

std::map<std::string, std::string> indexPcdFiles(const std::string& dir) {
  std::error_code ec;
  throwInputErrorUnless(std::filesystem::is_directory(dir, ec), dir + ": not a directory");
  std::map<std::string, std::string> index;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file() && it->path().extension() == ".pcd") {
      index.emplace(it->path().stem().string(), it->path().string());
    }
  }
  throwInputErrorUnless(!ec, dir + ": cannot list (" + ec.message() + ")");
  return index;
}

// With --segment: how the segmentation went, summed over scenes (as cairn eval-seg counts it).
struct SegmentationTally {
  int scenes = 0;
  int failed_scenes = 0;  // segmentation gave no scene (no table, nothing above it)
  int objects = 0;        // ground-truth objects in the clouds
  int segments = 0;
  int missed = 0;            // objects no segment stands for
  int over_segmented = 0;    // objects split into >= 2 significant segments
  int under_segmenting = 0;  // segments holding >= 2 objects
  int spurious = 0;          // segments matched to no object
  std::map<std::string, eval::SupportMappingReport> mapping;  // per method, summed

  void add(const eval::SceneSegmentationScore& s) {
    segments += s.segments;
    spurious += s.spurious_segments;
    under_segmenting += s.under_segmented;
    for (const auto& o : s.objects) {
      missed += o.missed();
      over_segmented += o.overSegmented();
    }
  }
  nlohmann::json toJson() const {
    nlohmann::json m = nlohmann::json::object();
    for (const auto& [method, r] : mapping) {
      m[method] = {{"segment_edges", r.edges},
                   {"internal_edges", r.internal_edges},
                   {"unmatched_edges", r.unmatched_edges},
                   {"merged_pairs", r.merged_pairs}};
    }
    return {{"scenes", scenes},
            {"failed_scenes", failed_scenes},
            {"objects", objects},
            {"segments", segments},
            {"missed_objects", missed},
            {"over_segmented_objects", over_segmented},
            {"under_segmenting_segments", under_segmenting},
            {"spurious_segments", spurious},
            {"mapping", m}};
  }
};

void add(eval::SupportMappingReport& sum, const eval::SupportMappingReport& r) {
  sum.edges += r.edges;
  sum.internal_edges += r.internal_edges;
  sum.unmatched_edges += r.unmatched_edges;
  sum.merged_pairs += r.merged_pairs;
}

nlohmann::json edgesJson(const reasoning::SupportProbabilities& p) {
  nlohmann::json edges = nlohmann::json::array();
  for (const auto& [pair, prob] : p) {
    if (prob <= 0.0) continue;
    edges.push_back({pair.first == kTableId ? nlohmann::json("table") : nlohmann::json(pair.first),
                     pair.second, prob});
  }
  return edges;
}

std::string fmt(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << v;
  return s.str();
}

void printSegmentation(const EvalArgs& args, const SegmentationTally& t,
                       const std::vector<std::string>& methods) {
  std::cout << "\nSelf-segmented input (" << args.segmenter << "; labels used only to score): "
            << t.scenes << " scenes, " << t.failed_scenes << " failed; " << t.objects
            << " objects, " << t.segments << " segments; objects missed " << t.missed
            << ", over-segmented " << t.over_segmented << "; segments under-segmenting "
            << t.under_segmenting << ", spurious " << t.spurious << "\n";
  std::cout << "Segment edges dropped (internal to one object / naming an unmatched segment), "
               "object pairs merged from several edges:";
  for (const auto& m : methods) {
    const auto it = t.mapping.find(m);
    if (it == t.mapping.end()) continue;
    std::cout << " " << m << " " << it->second.internal_edges << "/"
              << it->second.unmatched_edges << ", " << it->second.merged_pairs << ";";
  }
  std::cout << "\n";
}

void printTable(const std::vector<std::string>& methods,
                const std::map<std::string, MethodScores>& scores) {
  std::cout << "\nSupport relations, all pairs (edges from the table included) | without the "
               "table's pairs\n";
  std::cout << std::left << std::setw(10) << "method" << std::right << std::setw(8) << "P"
            << std::setw(8) << "R" << std::setw(8) << "F1" << std::setw(8) << "Brier"
            << std::setw(8) << "ECE" << "  |" << std::setw(8) << "P" << std::setw(8) << "R"
            << std::setw(8) << "F1" << std::setw(8) << "Brier" << std::setw(8) << "edges"
            << std::setw(8) << "pairs" << "\n";
  for (const auto& m : methods) {
    const auto& s = scores.at(m).all;
    std::cout << std::left << std::setw(10) << m << std::right << std::setw(8)
              << fmt(s.all.precision()) << std::setw(8) << fmt(s.all.recall()) << std::setw(8)
              << fmt(s.all.f1()) << std::setw(8) << fmt(s.all.brier()) << std::setw(8)
              << fmt(s.all.ece()) << "  |" << std::setw(8) << fmt(s.no_table.precision())
              << std::setw(8) << fmt(s.no_table.recall()) << std::setw(8)
              << fmt(s.no_table.f1()) << std::setw(8) << fmt(s.no_table.brier()) << std::setw(8)
              << s.all.truthEdges() << std::setw(8) << s.all.pairs() << "\n";
  }
  std::set<std::string> categories;
  for (const auto& [m, s] : scores) {
    for (const auto& [c, _] : s.categories) categories.insert(c);
  }
  std::size_t width = 20;
  for (const auto& c : categories) width = std::max(width, c.size() + 2);
  std::cout << "\nPer category: F1 / Brier (all pairs)\n" << std::left
            << std::setw(static_cast<int>(width)) << "category";
  for (const auto& m : methods) std::cout << std::setw(18) << m;
  std::cout << "\n";
  for (const auto& c : categories) {
    std::cout << std::left << std::setw(static_cast<int>(width)) << c;
    for (const auto& m : methods) {
      const auto& cats = scores.at(m).categories;
      auto it = cats.find(c);
      std::cout << std::setw(18)
                << (it == cats.end() ? std::string("-")
                                     : fmt(it->second.all.f1()) + " / " +
                                           fmt(it->second.all.brier()));
    }
    std::cout << "\n";
  }
  std::cout << "\nPaper, Table 1 (OSD, its own annotations): steq F1 0.813 Brier 0.314; "
               "steq-sp F1 0.868 Brier 0.158; prob F1 0.908 Brier 0.076\n";
}

int runEval(const EvalArgs& args) {
  std::vector<std::string> methods;
  for (const auto& m : args.methods) {
    if (m == "all") {
      methods = kAllMethods;
      break;
    }
    throwInputErrorUnless(std::find(kAllMethods.begin(), kAllMethods.end(), m) != kAllMethods.end(),
                          "--method: unknown method \"" + m +
                              "\" (steq, steq-sp, prob, prob-rest, all)");
    if (std::find(methods.begin(), methods.end(), m) == methods.end()) methods.push_back(m);
  }
  requireSamples(args.samples);
  throwInputErrorUnless(args.min_fraction > 0 && args.min_fraction <= 1,
                        "--min-fraction must be in (0, 1]");
  perception::SceneLoadOptions segment_load;  // --segment: the cloud's labels are ignored
  segment_load.labels = perception::LabelScheme::kNone;
  segment_load.segmentation.method = perception::segmentationMethodFromString(args.segmenter);
  std::string load_why;
  if (!segment_load.isValid(&load_why)) throw InputError("segmentation options: " + load_why);
  const eval::SupportGroundTruth truth = eval::supportGroundTruthFromJson(readJsonFile(args.gt));
  const auto files = indexPcdFiles(args.dataset);

  std::vector<const eval::SceneSupportTruth*> todo;
  for (const auto& [name, scene] : truth.scenes) {
    if (!args.scenes.empty() &&
        std::find(args.scenes.begin(), args.scenes.end(), name) == args.scenes.end()) {
      continue;
    }
    throwInputErrorUnless(files.count(name) > 0,
                          args.dataset + ": no file " + name + ".pcd for ground-truth scene " + name);
    todo.push_back(&scene);
  }
  throwInputErrorUnless(!todo.empty(), args.gt + ": no scene to evaluate");

  // Labelled clouds: mosd labels; fitting and sampling share --seed.
  const pipeline::PipelineOptions stages =
      pipelineOptions("mosd", args.iterations, args.samples, args.seed, 0);
  std::string why;
  if (!stages.isValid(&why)) throw InputError(why);

  perception::SceneLoadOptions
      truth_load;  // --segment: the labelled objects the segments are matched to
  truth_load.min_object_points = 0;

  std::map<std::string, MethodScores> scores;
  for (const auto& m : methods) scores[m];
  SegmentationTally seg_tally;
  StandingTally standing;
  std::string first_failure;
  nlohmann::json scene_json = nlohmann::json::object();
  Progress progress("eval", static_cast<int>(todo.size()));
  std::unique_ptr<report::EvalPage> page;
  if (!args.html.empty()) page = std::make_unique<report::EvalPage>(methods, "cairn eval: " + args.gt);
  for (const eval::SceneSupportTruth* t : todo) {
    const std::string& path = files.at(t->name);
    nlohmann::json sj = {{"category", t->category}};
    std::optional<perception::PointCloudScene> cloud_scene;
    std::map<int, int> segment_to_object;
    if (!args.segment) {
      cloud_scene = pipeline::loadCloud(path, stages);
    } else {
      const PointCloud cloud = perception::readPcd(path);
      const perception::PointCloudScene truth_scene =
          perception::makeScene(cloud, path, truth_load);
      ++seg_tally.scenes;
      seg_tally.objects += static_cast<int>(truth_scene.objects.size());
      try {
        cloud_scene = perception::makeScene(cloud, path, segment_load);
      } catch (const InputError& e) {
        // Nothing to analyse: every true edge of the scene is missed.
        ++seg_tally.failed_scenes;
        seg_tally.missed += static_cast<int>(truth_scene.objects.size());
        if (first_failure.empty()) first_failure = e.what();
        sj["segmentation"] = {{"error", e.what()}};
        std::cerr << "eval: " << e.what() << " (scored as no support found)\n";
      }
      if (cloud_scene) {
        const eval::SegmentOverlap overlap =
            eval::computeSegmentOverlap(cloud_scene->objects, truth_scene.objects);
        segment_to_object = eval::matchSegmentsToGroundTruth(overlap);
        const eval::SceneSegmentationScore score =
            eval::scoreSegmentation(overlap, args.min_fraction);
        seg_tally.add(score);
        nlohmann::json match = nlohmann::json::object();
        for (const auto& [segment, object] : segment_to_object) {
          match[std::to_string(segment)] = object;
        }
        sj["segmentation"] = {{"segments", score.segments},
                              {"segment_to_object", match},
                              {"spurious_segments", score.spurious_segments},
                              {"under_segmenting_segments", score.under_segmented}};
      }
    }
    std::optional<perception::ProbabilisticScene> scene;
    if (cloud_scene) scene = pipeline::fit(*cloud_scene, stages);
    if (page) page->addScene(*t, cloud_scene ? &*cloud_scene : nullptr);
    for (const auto& m : methods) {
      reasoning::SupportProbabilities p;
      if (scene) {
        reasoning::SupportGraph graph;
        if (m == "prob" || m == "prob-rest") {
          pipeline::PipelineOptions g = stages;
          g.graph.standing = m == "prob-rest";
          graph = pipeline::graph(*scene, g);
          if (g.graph.standing) {
            standing.add(t->name, graph);
            sj["standing"] = {{"drawn", graph.drawn},
                              {"stood", graph.stood},
                              {"acceptance", graph.acceptance()},
                              {"effective_samples", graph.effectiveSampleSize()},
                              {"stood_as_drawn", graph.stood_as_drawn},
                              {"redraws", graph.redraws},
                              {"repair_analyses", graph.repair_analyses},
                              {"conditioned", graph.conditioned}};
          }
        } else {
          reasoning::SupportAnalysisOptions a;
          a.method = m == "steq" ? reasoning::SupportMethod::kStaticEquilibrium
                                 : reasoning::SupportMethod::kSupportPolygon;
          graph = reasoning::deterministicSupportGraph(*scene, a);
        }
        if (args.segment) {
          eval::SupportMappingReport report;
          p = eval::mapSupportToObjects(graph, segment_to_object, &report);
          add(seg_tally.mapping[m], report);
        } else {
          p = graph.probabilities();
        }
      }
      if (page) page->addResult(m, p);
      const eval::SceneScore s = eval::scoreScene(*t, p);
      scores[m].add(t->category, s);
      sj[m] = {{"edges", edgesJson(p)}, {"f1", s.all.f1()}, {"brier", s.all.brier()}};
    }
    scene_json[t->name] = sj;
    progress.step(t->name);
  }
  progress.done();
  throwInputErrorUnless(!args.segment || seg_tally.failed_scenes < seg_tally.scenes,
                        "no scene could be segmented (first: " + first_failure + ")");
  printTable(methods, scores);
  if (standing.scenes > 0) {
    std::cout << "\nprob-rest, scenes that stand: " << standing.stood << " of " << standing.drawn
              << " drawn scenes stood over " << standing.scenes << " scenes (mean acceptance "
              << fmt(standing.sum_acceptance / standing.scenes) << ", smallest effective sample "
              << "size " << fmt(standing.min_ess) << " where conditioned; " << standing.stood_as_drawn
              << " stood as drawn, " << standing.redraws << " object redraws in "
              << standing.repair_analyses << " repair analyses)";
    if (standing.none_stood > 0) {
      std::cout << "; answered unconditioned (too few or no draws stood) in "
                << standing.none_stood << ": " << standing.none_names;
    }
    std::cout << "\n";
  }
  if (args.segment) printSegmentation(args, seg_tally, methods);

  if (!args.json.empty()) {
    nlohmann::json out;
    out["format"] = "cairn-support-eval/1";
    out["dataset"] = args.dataset;
    out["ground_truth"] = args.gt;
    out["settings"] = {{"samples", args.samples}, {"seed", args.seed},
                       {"iterations", args.iterations}};
    out["input"] = args.segment ? "segmented" : "labelled";
    if (args.segment) {
      out["settings"]["segmenter"] = args.segmenter;
      out["settings"]["min_fraction"] = args.min_fraction;
      out["segmentation"] = seg_tally.toJson();
    }
    for (const auto& m : methods) {
      nlohmann::json mj = scoreJson(scores[m].all);
      nlohmann::json cats = nlohmann::json::object();
      for (const auto& [c, s] : scores[m].categories) cats[c] = scoreJson(s);
      mj["categories"] = cats;
      out["methods"][m] = mj;
    }
    out["scenes"] = scene_json;
    writeJsonFile(args.json, out);
  }
  if (page) writeTextFile(args.html, page->html());
  return 0;
}

}  // namespace

void addEvalCommand(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Evaluate the support methods against ground truth as in the paper: precision, recall, F1, "
      "Brier score (all pairs and without the table's pairs), calibration error, per category.");
  cmd->add_option("--dataset", args->dataset, "folder searched recursively for NAME.pcd")
      ->required();
  cmd->add_option("--gt", args->gt, "ground truth (support-ground-truth/1 JSON)")->required();
  cmd->add_option("--method", args->methods,
                  "steq, steq-sp, prob, prob-rest or all (repeatable)");
  cmd->add_option("--scene", args->scenes, "evaluate only these scenes (repeatable)");
  cmd->add_option("-m,--samples", args->samples, "sampled scenes per support graph");
  cmd->add_option("--seed", args->seed, "seed of fitting and sampling")
      ->check(unsignedInteger());
  cmd->add_option("--iterations", args->iterations, "RANSAC iterations per object");
  cmd->add_option("--json", args->json, "write the scores (and per-scene edges) as JSON");
  cmd->add_option("--html", args->html,
                  "write the evaluation as a page: table, per-category bars, reliability diagram, "
                  "per-scene thumbnails with misses and false edges, worst first");
  CLI::Option* segment = cmd->add_flag("--segment", args->segment,
                "ignore the clouds' labels: segment each cloud (as --labels none), analyse the "
                "segments, and score each segment as the ground-truth object it overlaps most");
  cmd->add_option("--segmenter", args->segmenter, "segmentation method with --segment")
      ->check(CLI::IsMember({"lccp", "euclidean"}))
      ->needs(segment)
      ->capture_default_str();
  cmd->add_option("--min-fraction", args->min_fraction,
                  "with --segment: share of an object's points that makes a segment count for "
                  "over/under-segmentation (as cairn eval-seg)")
      ->needs(segment)
      ->capture_default_str();
  cmd->callback([args, &runner] { runner = [args] { return runEval(*args); }; });
}

}  // namespace cairn::cli
