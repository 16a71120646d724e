# cairn::eval: evaluation against ground truth (support metrics, support ground truth, the
# mapping of a graph on segments to ground-truth objects, segmentation matching). PCL is used
# only inside these .cpp files (PRIVATE).
cairn_add_library(eval SOURCES
  src/support_ground_truth.cpp
  src/support_metrics.cpp
  src/support_mapping.cpp
  src/segmentation_matching.cpp
  PUBLIC cairn::core cairn::perception cairn::reasoning
  PRIVATE cairn_pcl
)
