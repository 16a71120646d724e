#include "cairn/pipeline/pipeline.h"

#include <chrono>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cairn/core/error.h"
#include "cairn/core/json_read.h"
#include "cairn/planner/grasp_scheduler.h"
#include "cairn/planner/planning_scene.h"
#include "cairn/reasoning/removal_planner.h"
#include "cairn/reasoning/support_graph_io.h"

namespace cairn::pipeline {
namespace {

template <typename Options>
void requireValid(const Options& options, const char* what) {
  std::string why;
  if (!options.isValid(&why)) throw InputError(std::string(what) + " options: " + why);
}

nlohmann::json readJson(const std::string& path) { return readJsonFile(path); }

/// The file's extension in lower case (".PCD" is a .pcd).
std::string extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

/// Refuses `count` objects above options.max_objects (when set), naming `path`.
void requireObjectCount(size_t count, const PipelineOptions& options, const std::string& path) {
  throwInputErrorUnless(options.max_objects <= 0 ||
                            count <= static_cast<size_t>(options.max_objects),
                        path + ": " + std::to_string(count) + " objects, more than the " +
                            std::to_string(options.max_objects) + " this command takes");
}

/// Seconds since `start`.
double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

perception::PointCloudScene loadCloud(const std::string& pcd_path, const PipelineOptions& options,
                                      perception::SceneLoadReport* report) {
  requireValid(options.load, "scene load");
  return perception::loadScene(pcd_path, options.load, report);
}

perception::PointCloudScene sceneFromCloud(PointCloud cloud, std::string source,
                                           const PipelineOptions& options,
                                           perception::SceneLoadReport* report) {
  requireValid(options.load, "scene load");
  return perception::makeScene(std::move(cloud), std::move(source), options.load, report);
}

perception::ProbabilisticScene fit(
    const perception::PointCloudScene& cloud, const PipelineOptions& options,
    perception::FitSummary* summary,
    const std::function<void(const perception::ObjectFitSummary&)>& on_object) {
  requireValid(options.fit, "fitter");
  return perception::fitScene(cloud, options.fit, summary, on_object);
}

reasoning::SupportGraph graph(const perception::ProbabilisticScene& scene,
                              const PipelineOptions& options) {
  requireValid(options.graph, "support graph");
  return reasoning::estimateSupportGraph(scene, options.graph);
}

reasoning::RemovalPlan plan(const reasoning::SupportGraph& graph,
                            const reasoning::RemovalTask& task, const PipelineOptions& options) {
  requireValid(options.plan, "removal planner");
  return reasoning::planRemoval(graph, task, options.plan);
}

planner::GraspSchedule schedule(const reasoning::SupportGraph& graph,
                                const reasoning::RemovalPlan& plan,
                                const PipelineOptions& options) {
  requireValid(options.inflation, "uncertainty inflation");
  requireValid(options.schedule, "grasp planner");
  const planner::PlanningScene scene = planner::planningSceneFrom(graph.scene, options.inflation);
  return planner::scheduleGrasps(scene, plan, options.schedule);
}

perception::ProbabilisticScene loadProbabilisticScene(const std::string& path,
                                                      const PipelineOptions& options) {
  const std::string ext = extension(path);
  if (ext == ".json") {
    const nlohmann::json j = readJson(path);
    const std::string format = j.is_object() ? j.value("format", std::string()) : std::string();
    perception::ProbabilisticScene scene;
    try {
      if (format == reasoning::SupportGraph::kFormat) {
        scene = reasoning::supportGraphFromJson(j).scene;
      } else {
        throwInputErrorUnless(
            format == perception::ProbabilisticScene::kFormat,
            "neither a support graph (" + std::string(reasoning::SupportGraph::kFormat) +
                ") nor a probabilistic scene (" + perception::ProbabilisticScene::kFormat + ")");
        scene = perception::probabilisticSceneFromJson(j);
      }
    } catch (const InputError& e) {
      throw InputError(path + ": " + e.what());
    } catch (const nlohmann::json::exception& e) {
      throw InputError(path + ": " + e.what());
    }
    requireObjectCount(scene.objects.size(), options, path);
    return scene;
  }
  throwInputErrorUnless(ext == ".pcd", path +
                                           ": expected a .pcd cloud, a support graph .json or a "
                                           "probabilistic scene .json");
  const perception::PointCloudScene cloud = loadCloud(path, options);
  requireObjectCount(cloud.objects.size(), options, path);
  std::function<void(const perception::ObjectFitSummary&)> on_object;
  int done = 0;  // fitScene calls on_object serialized
  if (options.fit_progress) {
    on_object = [&](const perception::ObjectFitSummary& s) {
      options.fit_progress(s, ++done, static_cast<int>(cloud.objects.size()));
    };
  }
  perception::ProbabilisticScene scene = fit(cloud, options, nullptr, on_object);
  std::string unfit;
  for (const perception::ObjectDistribution& o : scene.objects) {
    if (o.fit) return scene;
    unfit += (unfit.empty() ? "" : "; ") + ("object " + std::to_string(o.id) + ": " + o.problem);
  }
  throw InputError(path + ": no object could be fitted" +
                   (unfit.empty() ? "" : " (" + unfit + ")"));
}

reasoning::SupportGraph loadSupportGraph(const std::string& path, const PipelineOptions& options) {
  requireValid(options.graph, "support graph");
  if (extension(path) == ".json") {
    const nlohmann::json j = readJson(path);
    const std::string format = j.is_object() ? j.value("format", std::string()) : std::string();
    if (format == reasoning::SupportGraph::kFormat) {
      reasoning::SupportGraph graph;
      try {
        graph = reasoning::supportGraphFromJson(j);
      } catch (const InputError& e) {
        throw InputError(path + ": " + e.what());
      }
      requireObjectCount(graph.objects.size(), options, path);
      return graph;
    }
  }
  const perception::ProbabilisticScene scene = loadProbabilisticScene(path, options);
  try {
    return graph(scene, options);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

PipelineResult run(const std::string& pcd_path, const reasoning::RemovalTask& task,
                   const PipelineOptions& options, Stage last) {
  PipelineResult r;
  auto start = std::chrono::steady_clock::now();
  r.cloud = loadCloud(pcd_path, options);
  r.seconds.load = since(start);
  if (last == Stage::kLoad) return r;
  start = std::chrono::steady_clock::now();
  r.scene = fit(r.cloud, options);
  r.seconds.fit = since(start);
  if (last == Stage::kFit) return r;
  start = std::chrono::steady_clock::now();
  r.graph = graph(r.scene, options);
  r.seconds.graph = since(start);
  if (last == Stage::kGraph) return r;
  start = std::chrono::steady_clock::now();
  r.plan = plan(r.graph, task, options);
  r.seconds.plan = since(start);
  if (last == Stage::kPlan) return r;
  throwInputErrorUnless(!r.plan.steps.empty(),
                        pcd_path + ": the removal planner found nothing to do");
  start = std::chrono::steady_clock::now();
  r.schedule = schedule(r.graph, r.plan, options);
  r.seconds.schedule = since(start);
  return r;
}

}  // namespace cairn::pipeline
