#pragma once
// Helpers shared by the cairn subcommands: output files, progress, number formatting.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cairn/perception/probabilistic_scene.h"
#include "cairn/pipeline/pipeline_options.h"
#include "cairn/reasoning/support_graph.h"

namespace cairn::cli {

/// Writes `j` (pretty-printed) to `path`; "-" means standard output.
/// @throws InputError when the file cannot be written.
void writeJsonFile(const std::string& path, const nlohmann::json& j);

/// Writes text to `path`. @throws InputError when the file cannot be written.
void writeTextFile(const std::string& path, const std::string& text);

/// Reads and parses a JSON file. @throws InputError naming the file on failure.
nlohmann::json readJsonFile(const std::string& path);

/// A progress bar on standard error (only drawn when stderr is a terminal; otherwise one line
/// per 10 %).
class Progress {
 public:
  Progress(std::string label, int total);
  void step(const std::string& item = {});
  void done();

 private:
  std::string label_;
  int total_;
  int count_ = 0;
  int last_decile_ = -1;
  bool tty_;
};

/// Names the objects of `scene` that were not fitted on stderr.
/// @throws InputError (naming `what`) when no object was fitted.
void requireFitted(const perception::ProbabilisticScene& scene, const std::string& what);

/// Pipeline options (cairn/pipeline/) with the CLI's common settings: the label scheme (mosd,
/// plain or none), RANSAC iterations, support-graph samples, one seed for fitting and sampling,
/// and the threads of both. @throws InputError for an unknown label scheme.
pipeline::PipelineOptions pipelineOptions(const std::string& labels, int iterations, int samples,
                                          std::uint64_t seed, int threads);

/// The probabilistic scene of a .pcd cloud: loaded with the label scheme `labels` (mosd, plain
/// or none) and fitted (FitterOptions defaults with these iterations, seed and threads). Objects
/// that cannot be fitted are named on stderr. @throws InputError for an unusable cloud, invalid
/// fitter options, or when no object could be fitted.
perception::ProbabilisticScene fitPcd(const std::string& path, const std::string& labels,
                                      int iterations, std::uint64_t seed, int threads);

/// The support graph a command works on: a support graph .json (cairn-support-graph/1) as it
/// is, or one estimated (SupportGraphOptions defaults with these samples, seed and threads) from
/// a probabilistic scene .json (cairn-probabilistic-scene/1) or a .pcd cloud fitted as fitPcd.
/// `max_objects` > 0: a cloud, scene or graph with more objects is refused as soon as it is read
/// (before fitting; pipeline::PipelineOptions::max_objects).
/// @throws InputError naming `path` for an unknown extension or format, an unusable file, too
///         many objects, or invalid options.
reasoning::SupportGraph loadSupportGraph(const std::string& path, const std::string& labels,
                                         int iterations, int samples, std::uint64_t seed,
                                         int threads,
                                         bool standing = reasoning::SupportGraphOptions{}.standing,
                                         int max_objects = 0);

/// The probabilistic posteriors by name: "prob" (the paper's) false, "prob-rest" (conditioned
/// on the scene standing) true. @throws InputError naming `option` for another name.
bool standingPosterior(const std::string& name, const std::string& option = "--method");
/// The name of the default posterior ("prob-rest" or "prob", SupportGraphOptions::standing).
std::string defaultPosterior();

/// estimateSupportGraph with a progress line per 10 % of the samples on stderr.
reasoning::SupportGraph estimateSupportGraphWithProgress(
    const perception::ProbabilisticScene& scene, reasoning::SupportGraphOptions options);

/// "1,2,5" ("-" when empty): object ids in a table cell or a message.
std::string idList(const std::vector<int>& ids);

}  // namespace cairn::cli
