#pragma once
/// @file
/// The one hand-off from a cloud to a grasp schedule: load -> fit -> graph -> plan -> schedule.
/// Each stage is callable alone (it validates only its own options) and returns the typed value
/// of its library; run() chains them and times each stage. The CLI, the clearing trials and the
/// benchmarks call these functions instead of writing the hand-off again.
///
/// Frames: everything is in the cloud's camera frame C (metres, radians); see the stages'
/// libraries. Determinism: the same input and options give the same results (the seeds are in the
/// options; thread counts do not change results).
///
/// Errors: every function throws InputError (cairn/core/error.h) for invalid options of its
/// stage ("STAGE options: reason") and for unusable input, naming the file where there is one.
/// Nothing is printed: objects that could not be fitted are listed in the scene
/// (ObjectDistribution::fit false with its `problem`) for the caller to report.

#include <functional>
#include <string>

#include "cairn/perception/point_cloud_scene.h"
#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/probabilistic_scene.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/pipeline/pipeline_options.h"
#include "cairn/planner/grasp_schedule.h"
#include "cairn/reasoning/removal_plan.h"
#include "cairn/reasoning/support_graph.h"

namespace cairn::pipeline {

/// The stages in order; run() stops after `last`.
enum class Stage { kLoad, kFit, kGraph, kPlan, kSchedule };

/// Wall time of each stage that ran, s (0 for a stage that did not run).
struct StageTimings {
  double load = 0.0;
  double fit = 0.0;
  double graph = 0.0;
  double plan = 0.0;
  double schedule = 0.0;
  double total() const { return load + fit + graph + plan + schedule; }
};

/// load: a .pcd file split into table and objects (options.load).
/// @throws InputError for invalid load options or an unusable file.
perception::PointCloudScene loadCloud(const std::string& pcd_path, const PipelineOptions& options,
                                      perception::SceneLoadReport* report = nullptr);

/// load: a cloud already in memory (a rendered or received one).
/// @throws InputError as loadCloud.
perception::PointCloudScene sceneFromCloud(PointCloud cloud, std::string source,
                                           const PipelineOptions& options,
                                           perception::SceneLoadReport* report = nullptr);

/// fit: the probabilistic scene of a cloud scene (options.fit). `summary` and `on_object` as
/// fitScene (cairn/perception/primitive_fitter.h).
/// @throws InputError for invalid fitter options.
perception::ProbabilisticScene fit(
    const perception::PointCloudScene& cloud, const PipelineOptions& options,
    perception::FitSummary* summary = nullptr,
    const std::function<void(const perception::ObjectFitSummary&)>& on_object = {});

/// graph: the Monte Carlo support graph (options.graph).
/// @throws InputError for invalid graph options or an unusable scene.
reasoning::SupportGraph graph(const perception::ProbabilisticScene& scene,
                              const PipelineOptions& options);

/// plan: the removal plan of `task` on the graph's per-sample edges (options.plan).
/// @throws InputError as planRemoval (cairn/reasoning/removal_planner.h).
reasoning::RemovalPlan plan(const reasoning::SupportGraph& graph,
                            const reasoning::RemovalTask& task, const PipelineOptions& options);

/// schedule: the grasp schedule of `plan` in the graph's scene (its most likely primitives
/// inflated by options.inflation; options.schedule).
/// @throws InputError as planningSceneFrom and scheduleGrasps (cairn/planner/).
planner::GraspSchedule schedule(const reasoning::SupportGraph& graph,
                                const reasoning::RemovalPlan& plan, const PipelineOptions& options);

/// The probabilistic scene of a file: a .pcd loaded and fitted, a probabilistic scene .json
/// (cairn-probabilistic-scene/1) as it is, or a support graph .json (cairn-support-graph/1): its
/// scene.
/// @throws InputError naming the file for an unknown extension or format, unusable content, or
///         a .pcd of which no object could be fitted.
perception::ProbabilisticScene loadProbabilisticScene(const std::string& path,
                                                      const PipelineOptions& options);

/// The support graph of a file: a support graph .json as it is; a probabilistic scene .json or a
/// .pcd (loaded, fitted) estimated with options.graph. The graph options are checked first.
/// @throws InputError naming the file as loadProbabilisticScene.
reasoning::SupportGraph loadSupportGraph(const std::string& path, const PipelineOptions& options);

/// Everything the stages made (the ones after `last` stay default).
struct PipelineResult {
  perception::PointCloudScene cloud;
  perception::ProbabilisticScene scene;
  reasoning::SupportGraph graph;
  reasoning::RemovalPlan plan;
  planner::GraspSchedule schedule;
  StageTimings seconds;
};

/// The stages from loading `pcd_path` up to `last`, timed.
/// @throws InputError as the stages; with `last` = kSchedule also when the plan has no steps.
PipelineResult run(const std::string& pcd_path, const reasoning::RemovalTask& task,
                   const PipelineOptions& options, Stage last = Stage::kSchedule);

}  // namespace cairn::pipeline
