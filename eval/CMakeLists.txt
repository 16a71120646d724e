# cairn::eval: evaluation against ground truth (support metrics, support ground truth, the
# mapping of a graph on segments to ground-truth objects, segmentation matching) and against the
# true world: the clearing trials, which sit on synthetic (renderer + Bullet) and the pipeline
# (perception, reasoning, planner). PCL is used only inside these .cpp files (PRIVATE).
cairn_add_library(eval SOURCES
  src/support_ground_truth.cpp
  src/support_metrics.cpp
  src/support_mapping.cpp
  src/segmentation_matching.cpp
  src/trial_scene.cpp
  src/trial_policy.cpp
  src/step_execution.cpp
  src/clearing_trial.cpp
  src/trial_report.cpp
  PUBLIC cairn::core cairn::perception cairn::reasoning cairn::synthetic cairn::pipeline
  PRIVATE cairn_pcl
)
