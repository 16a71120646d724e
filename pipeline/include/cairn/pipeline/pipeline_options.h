#pragma once
/// @file
/// Options of the pipeline (cairn/pipeline/pipeline.h): one struct per stage, as the stage's own
/// library defines it. Nothing is copied between stages: the fitter's seed and the support
/// graph's seed are separate fields (the CLI sets both from its --seed).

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

  /// True when every stage's options are valid; otherwise false with "STAGE options: reason"
  /// in *why (if not null).
  bool isValid(std::string* why) const;
};

}  // namespace cairn::pipeline
