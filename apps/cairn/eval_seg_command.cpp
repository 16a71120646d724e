// cairn eval-seg: segments every .pcd under a dataset folder with its labels ignored and compares
// the segments with the mOSD ground-truth objects (ids = label / 10), overall and per category.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/eval/segmentation_matching.h"
#include "cairn/perception/pcd_io.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/perception/segmentation.h"
#include "command.h"
#include "common.h"

namespace cairn::cli {
namespace {

struct EvalSegArgs {
  std::string dataset;
  std::string method = "lccp";
  std::string json;
  std::string support;  // categories; default DATASET/support.json when present
  double min_fraction = 0.1;
  perception::SegmentationOptions options;
};

// Sums over objects and segments of a set of scenes.
struct Tally {
  int scenes = 0;
  int failed_scenes = 0;
  int objects = 0;
  int segments = 0;
  int missed = 0;
  int over_segmented = 0;
  int under_segmented = 0;
  int spurious = 0;
  double precision_sum = 0;  // per-object precision, summed over objects
  double recall_sum = 0;
  std::size_t points = 0, predicted = 0, correct = 0;  // point counts (micro averages)

  void add(const eval::SceneSegmentationScore& s) {
    ++scenes;
    segments += s.segments;
    under_segmented += s.under_segmented;
    spurious += s.spurious_segments;
    for (const auto& o : s.objects) {
      ++objects;
      missed += o.missed();
      over_segmented += o.overSegmented();
      precision_sum += o.precision();
      recall_sum += o.recall();
      points += o.points;
      predicted += o.predicted;
      correct += o.correct;
    }
  }
  void addFailed(int gt_objects) {
    ++scenes;
    ++failed_scenes;
    objects += gt_objects;
    missed += gt_objects;
  }
  void merge(const Tally& t) {
    scenes += t.scenes;
    failed_scenes += t.failed_scenes;
    objects += t.objects;
    segments += t.segments;
    missed += t.missed;
    over_segmented += t.over_segmented;
    under_segmented += t.under_segmented;
    spurious += t.spurious;
    precision_sum += t.precision_sum;
    recall_sum += t.recall_sum;
    points += t.points;
    predicted += t.predicted;
    correct += t.correct;
  }
  double precision() const { return objects ? precision_sum / objects : 0.0; }
  double recall() const { return objects ? recall_sum / objects : 0.0; }
  double pointPrecision() const {
    return predicted ? static_cast<double>(correct) / predicted : 0.0;
  }
  double pointRecall() const { return points ? static_cast<double>(correct) / points : 0.0; }

  nlohmann::json toJson() const {
    return {{"scenes", scenes},
            {"failed_scenes", failed_scenes},
            {"objects", objects},
            {"segments", segments},
            {"precision", precision()},
            {"recall", recall()},
            {"point_precision", pointPrecision()},
            {"point_recall", pointRecall()},
            {"over_segmented_objects", over_segmented},
            {"under_segmenting_segments", under_segmented},
            {"missed_objects", missed},
            {"spurious_segments", spurious}};
  }
};

std::vector<std::filesystem::path> findPcdFiles(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  throwInputErrorUnless(fs::is_directory(dir, ec), dir + ": not a directory");
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file() && it->path().extension() == ".pcd") files.push_back(it->path());
  }
  throwInputErrorUnless(!ec, dir + ": cannot list (" + ec.message() + ")");
  throwInputErrorUnless(!files.empty(), dir + ": no .pcd file found");
  std::sort(files.begin(), files.end());
  return files;
}

std::map<std::string, std::string> readCategories(const EvalSegArgs& a) {
  std::string path = a.support;
  if (path.empty()) {
    const auto candidate = std::filesystem::path(a.dataset) / "support.json";
    if (!std::filesystem::exists(candidate)) return {};
    path = candidate.string();
  }
  const nlohmann::json j = readJsonFile(path);
  std::map<std::string, std::string> categories;
  if (!j.contains("scenes") || !j["scenes"].is_object()) {
    throw InputError(path + ": no \"scenes\" object");
  }
  for (const auto& [name, scene] : j["scenes"].items()) {
    if (scene.is_object() && scene.contains("category") && scene["category"].is_string()) {
      categories[name] = scene["category"].get<std::string>();
    }
  }
  return categories;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", v);
  return buf;
}

std::string tableRow(const std::string& name, const Tally& t) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%-18s %6d %7d %8d %6s %6s %6s %6s %5d %5d %6d %8d %6d\n",
                name.c_str(), t.scenes, t.objects, t.segments, fmt(t.precision()).c_str(),
                fmt(t.recall()).c_str(), fmt(t.pointPrecision()).c_str(),
                fmt(t.pointRecall()).c_str(), t.over_segmented, t.under_segmented, t.missed,
                t.spurious, t.failed_scenes);
  return buf;
}

int run(const EvalSegArgs& a) {
  perception::SegmentationOptions options = a.options;
  options.method = perception::segmentationMethodFromString(a.method);
  std::string why;
  if (!options.isValid(&why)) throw InputError("eval-seg: " + why);
  throwInputErrorUnless(a.min_fraction > 0 && a.min_fraction <= 1,
                        "eval-seg: --min-fraction must be in (0, 1]");
  const auto files = findPcdFiles(a.dataset);
  const auto categories = readCategories(a);

  Tally overall;
  std::map<std::string, Tally> by_category;
  nlohmann::json scenes = nlohmann::json::array();
  perception::SceneLoadOptions gt_options;  // mOSD labels
  gt_options.min_object_points = 0;
  gt_options.table = options.table;
  int index = 0;
  double total_seconds = 0;
  std::string first_failure;
  for (const auto& file : files) {
    ++index;
    const std::string name = file.stem().string();
    const auto c = categories.find(name);
    const std::string category = c == categories.end() ? "uncategorized" : c->second;
    nlohmann::json scene_json = {{"name", name}, {"file", file.string()}, {"category", category}};
    std::cerr << "eval-seg [" << index << "/" << files.size() << "] " << name << ": " << std::flush;
    perception::PointCloudScene gt;
    try {
      gt = perception::makeScene(perception::readPcd(file.string()), file.string(), gt_options);
    } catch (const InputError& e) {
      // No usable ground truth: not part of the evaluation.
      std::cerr << "skipped (" << e.what() << ")\n";
      scene_json["skipped"] = e.what();
      scenes.push_back(scene_json);
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    Tally scene_tally;
    try {
      perception::SegmentationReport report;
      const perception::PointCloudScene segmented =
          perception::segmentScene(gt.cloud, file.string(), options, &report);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      total_seconds += seconds;
      const eval::SceneSegmentationScore score = eval::scoreSegmentation(
          eval::computeSegmentOverlap(segmented.objects, gt.objects), a.min_fraction);
      scene_tally.add(score);
      nlohmann::json objects = nlohmann::json::array();
      for (const auto& o : score.objects) {
        objects.push_back({{"id", o.object_id},
                           {"points", o.points},
                           {"segments", o.segments},
                           {"precision", o.precision()},
                           {"recall", o.recall()},
                           {"over_segmented", o.overSegmented()}});
      }
      scene_json["objects"] = objects;
      scene_json["segments"] = score.segments;
      scene_json["under_segmenting_segments"] = score.under_segmented;
      scene_json["spurious_segments"] = score.spurious_segments;
      scene_json["supervoxels"] = report.supervoxels;
      scene_json["seconds"] = seconds;
      std::cerr << score.segments << " segments for " << score.objects.size()
                << " objects, precision " << fmt(scene_tally.precision()) << " recall "
                << fmt(scene_tally.recall()) << " (" << fmt(seconds) << " s)\n";
    } catch (const InputError& e) {
      scene_tally.addFailed(static_cast<int>(gt.objects.size()));
      scene_json["error"] = e.what();
      if (first_failure.empty()) first_failure = e.what();
      std::cerr << "segmentation failed: " << e.what() << "\n";
    }
    overall.merge(scene_tally);
    by_category[category].merge(scene_tally);
    scenes.push_back(scene_json);
  }
  throwInputErrorUnless(overall.scenes > 0, a.dataset + ": no scene with mOSD ground-truth labels");
  throwInputErrorUnless(overall.failed_scenes < overall.scenes,
                        a.dataset + ": no scene could be segmented (first: " + first_failure + ")");

  std::ostringstream text;
  text << "cairn eval-seg: " << a.method << " on " << a.dataset << " (" << overall.scenes
       << " scenes, " << fmt(total_seconds) << " s segmenting)\n"
       << "precision/recall: mean over objects of the matched segments' points; P(pts)/R(pts):\n"
       << "over all points. over: objects split into >= 2 segments holding >= "
       << fmt(a.min_fraction) << " of them each;\n"
       << "under: segments holding >= that share of >= 2 objects.\n\n";
  char header[256];
  std::snprintf(header, sizeof(header), "%-18s %6s %7s %8s %6s %6s %6s %6s %5s %5s %6s %8s %6s\n",
                "category", "scenes", "objects", "segments", "prec", "recall", "P(pts)", "R(pts)",
                "over", "under", "missed", "spurious", "failed");
  text << header;
  for (const auto& [name, t] : by_category) text << tableRow(name, t);
  text << tableRow("all", overall);
  std::cout << text.str();

  if (!a.json.empty()) {
    nlohmann::json categories_json = nlohmann::json::object();
    for (const auto& [name, t] : by_category) categories_json[name] = t.toJson();
    const nlohmann::json out = {{"format", "cairn-eval-seg/1"},
                                {"dataset", a.dataset},
                                {"method", a.method},
                                {"min_fraction", a.min_fraction},
                                {"options",
                                 {{"voxel_resolution", options.voxel_resolution},
                                  {"seed_resolution", options.seed_resolution},
                                  {"concavity_tolerance_deg", options.concavity_tolerance_deg},
                                  {"smoothness_threshold", options.smoothness_threshold},
                                  {"extended_convexity", options.extended_convexity},
                                  {"sanity_criterion", options.sanity_criterion},
                                  {"min_supervoxels", options.min_supervoxels},
                                  {"cluster_tolerance", options.cluster_tolerance},
                                  {"min_segment_points", options.min_segment_points},
                                  {"min_height", options.min_height},
                                  {"table_distance_threshold", options.table.distance_threshold}}},
                                {"overall", overall.toJson()},
                                {"categories", categories_json},
                                {"scenes", scenes}};
    writeJsonFile(a.json, out);
  }
  return 0;
}

}  // namespace

void addEvalSegCommand(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<EvalSegArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval-seg",
      "Segment every .pcd under a dataset folder (labels ignored) and compare the segments with "
      "the mOSD ground-truth objects (ids = label / 10): per-object precision / recall, over- and "
      "under-segmentation, per category (from support.json).");
  cmd->add_option("--dataset", args->dataset, "folder searched recursively for .pcd files")
      ->required();
  cmd->add_option("--method", args->method, "segmentation method")
      ->check(CLI::IsMember({"lccp", "euclidean"}))
      ->capture_default_str();
  cmd->add_option("--json", args->json, "also write the results as JSON to this file (- stdout)");
  cmd->add_option("--support", args->support,
                  "support.json giving each scene's category (default: DATASET/support.json)");
  cmd->add_option("--min-fraction", args->min_fraction,
                  "share of an object's points that makes a segment count for over/under-"
                  "segmentation")
      ->capture_default_str();
  perception::SegmentationOptions& o = args->options;
  cmd->add_option("--voxel", o.voxel_resolution, "LCCP supervoxel voxel size, m")
      ->capture_default_str();
  cmd->add_option("--seed-resolution", o.seed_resolution, "LCCP supervoxel seed spacing, m")
      ->capture_default_str();
  cmd->add_option("--concavity", o.concavity_tolerance_deg, "LCCP concavity tolerance, deg")
      ->capture_default_str();
  cmd->add_option("--smoothness", o.smoothness_threshold, "LCCP smoothness threshold (0: off)")
      ->capture_default_str();
  cmd->add_option("--extended-convexity", o.extended_convexity,
                  "LCCP: an edge must also be convex to its neighbours (true/false)")
      ->capture_default_str();
  cmd->add_option("--sanity", o.sanity_criterion, "LCCP sanity criterion (true/false)")
      ->capture_default_str();
  cmd->add_option("--cluster-tolerance", o.cluster_tolerance, "Euclidean cluster tolerance, m")
      ->capture_default_str();
  cmd->add_option("--min-segment-points", o.min_segment_points, "smaller segments are dropped")
      ->capture_default_str();
  cmd->add_option("--min-height", o.min_height, "object points are this high above the table, m")
      ->capture_default_str();
  cmd->callback([&runner, args] { runner = [args] { return run(*args); }; });
}

}  // namespace cairn::cli
