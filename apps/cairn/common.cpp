#include "common.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/core/json_read.h"
#include "cairn/core/output_file.h"
#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/reasoning/support_graph_io.h"
#include "option_checks.h"

namespace cairn::cli {

void writeTextFile(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    return;
  }
  OutputFile out(path);  // replaces `path` only when the whole text was written
  out.stream() << text;
  out.commit();
}

void writeJsonFile(const std::string& path, const nlohmann::json& j) {
  writeTextFile(path, j.dump(2) + "\n");
}

nlohmann::json readJsonFile(const std::string& path) { return cairn::readJsonFile(path); }

Progress::Progress(std::string label, int total)
    : label_(std::move(label)), total_(total), tty_(isatty(STDERR_FILENO) != 0) {}

void Progress::step(const std::string& item) {
  ++count_;
  if (total_ <= 0) return;
  if (tty_) {
    const int width = 30;
    const int filled = width * count_ / total_;
    std::cerr << "\r" << label_ << " [" << std::string(filled, '#')
              << std::string(width - filled, '.') << "] " << count_ << "/" << total_ << " "
              << item << "\033[K" << std::flush;
  } else {
    const int decile = 10 * count_ / total_;
    if (decile != last_decile_) {
      last_decile_ = decile;
      std::cerr << label_ << ": " << count_ << "/" << total_ << (item.empty() ? "" : " ") << item
                << "\n";
    }
  }
}

void Progress::done() {
  if (tty_ && total_ > 0) std::cerr << "\n";
}

ProbabilisticScene fitPcd(const std::string& path, const std::string& labels, int iterations,
                          std::uint64_t seed, int threads) {
  SceneLoadOptions load;
  load.labels = labelSchemeFromString(labels);
  const PointCloudScene cloud = loadScene(path, load);
  FitterOptions fit;
  fit.iterations = iterations;
  fit.seed = seed;
  fit.threads = threads;
  std::string why;
  if (!fit.isValid(&why)) throw InputError("fitter options: " + why);
  Progress progress("fitting " + std::to_string(cloud.objects.size()) + " objects",
                    static_cast<int>(cloud.objects.size()));
  ProbabilisticScene scene = fitScene(cloud, fit, nullptr, [&](const ObjectFitSummary& s) {
    progress.step("object " + std::to_string(s.id));
  });
  progress.done();
  requireFitted(scene, path);
  return scene;
}

void requireFitted(const ProbabilisticScene& scene, const std::string& what) {
  bool any_fit = false;
  for (const ObjectDistribution& o : scene.objects) {
    if (!o.fit) {
      std::cerr << "cairn: warning: object " << o.id << " not fitted: " << o.problem << "\n";
    }
    any_fit |= o.fit;
  }
  throwInputErrorUnless(any_fit, what + ": no object could be fitted");
}

SupportGraph loadSupportGraph(const std::string& path, const std::string& labels, int iterations,
                              int samples, std::uint64_t seed, int threads) {
  const std::string ext = lowerExtension(path);
  SupportGraphOptions options;
  options.samples = samples;
  options.seed = seed;
  options.threads = threads;
  std::string why;
  if (!options.isValid(&why)) throw InputError("support graph options: " + why);
  if (ext == ".json") {
    const nlohmann::json j = readJsonFile(path);
    const std::string format = j.is_object() ? j.value("format", std::string()) : std::string();
    try {
      if (format == SupportGraph::kFormat) return supportGraphFromJson(j);
      throwInputErrorUnless(format == ProbabilisticScene::kFormat,
                            "neither a support graph (" + std::string(SupportGraph::kFormat) +
                                ") nor a probabilistic scene (" + ProbabilisticScene::kFormat +
                                ")");
      return estimateSupportGraphWithProgress(probabilisticSceneFromJson(j), options);
    } catch (const InputError& e) {
      throw InputError(path + ": " + e.what());
    }
  }
  throwInputErrorUnless(ext == ".pcd", path +
                                           ": expected a .pcd cloud, a support graph .json or a "
                                           "probabilistic scene .json");
  return estimateSupportGraphWithProgress(fitPcd(path, labels, iterations, seed, threads),
                                          options);
}

SupportGraph estimateSupportGraphWithProgress(const ProbabilisticScene& scene,
                                              SupportGraphOptions options) {
  Progress progress("support graph: m = " + std::to_string(options.samples) + " samples",
                    options.samples);
  options.progress = [&](int, int) { progress.step(); };
  SupportGraph graph = estimateSupportGraph(scene, options);
  progress.done();
  return graph;
}

std::string idList(const std::vector<int>& ids) {
  if (ids.empty()) return "-";
  std::ostringstream s;
  for (std::size_t i = 0; i < ids.size(); ++i) s << (i ? "," : "") << ids[i];
  return s.str();
}

}  // namespace cairn::cli
