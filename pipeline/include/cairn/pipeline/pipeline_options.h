#pragma once
/// @file
/// Options of the pipeline (cairn/pipeline/pipeline.h): one struct per stage, as the stage's own
/// library defines it. Nothing is copied between stages: the fitter's seed and the support
/// graph's seed are separate fields (the CLI sets both from its --seed).

#include <functional>
#include <string>

#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/planner/grasp_scheduler.h"
#include "cairn/planner/planning_scene.h"
#include "cairn/reasoning/removal_planner.h"
#include "cairn/reasoning/support_graph.h"

namespace cairn::pipeline {

/// Every stage's options.
struct PipelineOptions {
  perception::SceneLoadOptions load;        ///< load: labels, table fit, segmentation
  perception::FitterOptions fit;            ///< fit: RANSAC per object
  reasoning::SupportGraphOptions graph;     ///< graph: Monte Carlo support graph
  reasoning::RemovalPlannerOptions plan;    ///< plan: removal order and braces
  planner::UncertaintyInflation inflation;  ///< schedule: objects grown by their uncertainty
  planner::GraspSchedulerOptions schedule;  ///< schedule: grasps and motions

  /// Fitting progress of loadProbabilisticScene and loadSupportGraph when they fit a .pcd:
  /// called as each object is fitted (serialized, from the fitter's threads) with its summary,
  /// the objects fitted so far and the objects of the cloud. Empty: none.
  std::function<void(const perception::ObjectFitSummary& object, int done, int total)> fit_progress;
  /// When > 0: loadProbabilisticScene and loadSupportGraph refuse a cloud, scene or graph with
  /// more objects than this as soon as it is read, before the fit and the graph (minutes on a
  /// scene of hundreds of objects). The CLI's plan and schedule set kMaxStabilityObjects, the
  /// most the removal planner takes. 0: no limit.
  int max_objects = 0;

  /// True when every stage's options are valid; otherwise false with "STAGE options: reason"
  /// in *why (if not null).
  bool isValid(std::string* why) const;
};

}  // namespace cairn::pipeline
