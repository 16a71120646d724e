#pragma once
/// @file
/// Carrying a support graph about predicted segments over to ground-truth objects, so that a
/// support analysis of a self-segmented cloud can be scored against the ground truth of the
/// labelled cloud (`cairn eval --segment`).
///
/// Each segment stands for the ground-truth object it overlaps most (the segment -> object map
/// of matchSegmentsToGroundTruth, cairn/eval/segmentation_matching.h); the table stays the
/// table (kTableId). An edge (a, b) between segments becomes the edge (object(a), object(b)):
///  - edges between two segments of one object (over-segmentation) are dropped (internal);
///  - edges naming a segment matched to no object (e.g. a piece of the table edge) are dropped
///    (unmatched);
///  - when several segment edges land on one object pair, that pair holds in a sample when any
///    of them does: for a graph with per-sample edges, P(object pair) = (analysed samples in
///    which some segment edge maps to the pair) / (analysed samples), the Monte Carlo estimate
///    of the union; without per-sample edges, the largest of their probabilities (a lower bound
///    of the union).
/// Objects that no segment stands for (missed, or merged into another object's segment) get no
/// edge, so their true support counts as missed.

#include <map>

#include "cairn/eval/support_metrics.h"
#include "cairn/reasoning/support_graph.h"

namespace cairn::eval {

/// What the mapping dropped or merged, counted over the graph's distinct edges.
struct SupportMappingReport {
  int edges = 0;            ///< distinct segment edges of the graph
  int internal_edges = 0;   ///< between two segments of the same object (dropped)
  int unmatched_edges = 0;  ///< naming a segment matched to no object (dropped)
  int merged_pairs = 0;     ///< object pairs reached by two or more segment edges
};

/// The probabilities of `graph`'s edges with segment ids replaced by object ids through
/// `segment_to_object` (segment id -> ground-truth object id, kTableId never a key), as
/// described in the file comment. `report`, when given, receives the counts.
/// @throws InputError when `segment_to_object` maps a segment to kTableId.
reasoning::SupportProbabilities mapSupportToObjects(const reasoning::SupportGraph& graph,
                                                    const std::map<int, int>& segment_to_object,
                                                    SupportMappingReport* report = nullptr);

}  // namespace cairn::eval
