#include "common.h"

#include <unistd.h>

#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/core/json_read.h"
#include "cairn/core/output_file.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/pipeline/pipeline.h"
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

pipeline::PipelineOptions pipelineOptions(const std::string& labels, int iterations, int samples,
                                          std::uint64_t seed, int threads) {
  pipeline::PipelineOptions options;
  options.load.labels = perception::labelSchemeFromString(labels);
  options.fit.iterations = iterations;
  options.fit.seed = seed;
  options.fit.threads = threads;
  options.graph.samples = samples;
  options.graph.seed = seed;
  options.graph.threads = threads;
  return options;
}

perception::ProbabilisticScene fitPcd(const std::string& path, const std::string& labels,
                                      int iterations, std::uint64_t seed, int threads) {
  const pipeline::PipelineOptions options =
      pipelineOptions(labels, iterations, reasoning::SupportGraphOptions{}.samples, seed, threads);
  const perception::PointCloudScene cloud = pipeline::loadCloud(path, options);
  Progress progress("fitting " + std::to_string(cloud.objects.size()) + " objects",
                    static_cast<int>(cloud.objects.size()));
  perception::ProbabilisticScene scene =
      pipeline::fit(cloud, options, nullptr, [&](const perception::ObjectFitSummary& s) {
        progress.step("object " + std::to_string(s.id));
      });
  progress.done();
  requireFitted(scene, path);
  return scene;
}

void requireFitted(const perception::ProbabilisticScene& scene, const std::string& what) {
  bool any_fit = false;
  for (const perception::ObjectDistribution& o : scene.objects) {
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

std::string defaultPosterior() {
  return reasoning::SupportGraphOptions{}.standing ? "prob-rest" : "prob";
}

reasoning::SupportGraph loadSupportGraph(const std::string& path, const std::string& labels,
                                         int iterations, int samples, std::uint64_t seed,
                                         int threads, bool standing, int max_objects) {
  pipeline::PipelineOptions options = pipelineOptions(labels, iterations, samples, seed, threads);
  options.graph.standing = standing;
  options.max_objects = max_objects;
  std::optional<Progress> fitting;  // made at the first object, when the count is known
  options.fit_progress = [&](const perception::ObjectFitSummary& s, int done, int total) {
    if (!fitting) fitting.emplace("fitting " + std::to_string(total) + " objects", total);
    fitting->step("object " + std::to_string(s.id));
    if (done == total) fitting->done();
  };
  Progress progress("support graph: m = " + std::to_string(samples) + " samples", samples);
  options.graph.progress = [&](int, int) { progress.step(); };
  reasoning::SupportGraph graph = pipeline::loadSupportGraph(path, options);
  progress.done();
  requireFitted(graph.scene, path);
  return graph;
}

reasoning::SupportGraph estimateSupportGraphWithProgress(
    const perception::ProbabilisticScene& scene, reasoning::SupportGraphOptions options) {
  Progress progress("support graph: m = " + std::to_string(options.samples) + " samples",
                    options.samples);
  options.progress = [&](int, int) { progress.step(); };
  reasoning::SupportGraph graph = reasoning::estimateSupportGraph(scene, options);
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
