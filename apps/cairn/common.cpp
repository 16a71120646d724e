#include "common.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/reasoning/support_graph_io.h"

namespace cairn::cli {

void writeTextFile(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    return;
  }
  std::ofstream out(path);
  throwInputErrorUnless(static_cast<bool>(out), path + ": cannot open for writing");
  out << text;
  out.close();
  throwInputErrorUnless(static_cast<bool>(out), path + ": write failed");
}

void writeJsonFile(const std::string& path, const nlohmann::json& j) {
  writeTextFile(path, j.dump(2) + "\n");
}

nlohmann::json readJsonFile(const std::string& path) {
  std::ifstream in(path);
  throwInputErrorUnless(static_cast<bool>(in), path + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ": not valid JSON (" + e.what() + ")");
  }
}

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
  ProbabilisticScene scene = fitScene(cloud, fit);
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

bool standingPosterior(const std::string& name, const std::string& option) {
  if (name == "prob-rest") return true;
  throwInputErrorUnless(name == "prob", option + ": unknown posterior \"" + name +
                                            "\" (prob: the paper's, prob-rest: conditioned "
                                            "on the scene standing)");
  return false;
}

std::string defaultPosterior() { return SupportGraphOptions{}.standing ? "prob-rest" : "prob"; }

SupportGraph loadSupportGraph(const std::string& path, const std::string& labels, int iterations,
                              int samples, std::uint64_t seed, int threads, bool standing) {
  const std::string ext = std::filesystem::path(path).extension().string();
  SupportGraphOptions options;
  options.standing = standing;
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
      return estimateSupportGraph(probabilisticSceneFromJson(j), options);
    } catch (const InputError& e) {
      throw InputError(path + ": " + e.what());
    }
  }
  throwInputErrorUnless(ext == ".pcd", path +
                                           ": expected a .pcd cloud, a support graph .json or a "
                                           "probabilistic scene .json");
  return estimateSupportGraph(fitPcd(path, labels, iterations, seed, threads), options);
}

std::string idList(const std::vector<int>& ids) {
  if (ids.empty()) return "-";
  std::ostringstream s;
  for (std::size_t i = 0; i < ids.size(); ++i) s << (i ? "," : "") << ids[i];
  return s.str();
}

}  // namespace cairn::cli
