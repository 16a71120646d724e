#pragma once
/// @file
/// Comparing a segmentation with ground-truth objects: point overlaps, the segment -> object
/// matching, and per-object precision / recall with over- and under-segmentation.

#include <cstddef>
#include <map>
#include <utility>
#include <vector>

#include "cairn/perception/point_cloud_scene.h"

namespace cairn::eval {

/// How many points each (segment, ground-truth object) pair shares.
struct SegmentOverlap {
  std::map<std::pair<int, int>, std::size_t> shared;  ///< (segment id, object id) -> points
  std::map<int, std::size_t> segment_points;          ///< segment id -> its points
  std::map<int, std::size_t> object_points;           ///< object id -> its points
};

/// The overlaps of `segments` with `ground_truth` (both in the same frame, m). A point is shared
/// when both hold the same cloud index (ObjectPoints::pixel >= 0 on both sides), or else, for
/// points without an index, when the nearest ground-truth point is within `max_distance` m (then
/// the point counts for that nearest point's object).
SegmentOverlap computeSegmentOverlap(const std::vector<perception::ObjectPoints>& segments,
                                     const std::vector<perception::ObjectPoints>& ground_truth,
                                     double max_distance = 0.002);

/// Segment id -> the ground-truth object id it shares most points with (ties: the lower id);
/// segments sharing no point with any object are absent.
std::map<int, int> matchSegmentsToGroundTruth(const SegmentOverlap& overlap);

/// matchSegmentsToGroundTruth(computeSegmentOverlap(segments, ground_truth, max_distance)).
std::map<int, int> matchSegmentsToGroundTruth(
    const std::vector<perception::ObjectPoints>& segments,
    const std::vector<perception::ObjectPoints>& ground_truth, double max_distance = 0.002);

/// The segmentation quality of one ground-truth object.
struct ObjectSegmentationScore {
  int object_id = 0;
  std::size_t points = 0;     ///< ground-truth points
  std::size_t predicted = 0;  ///< points of the segments matched to this object
  std::size_t correct = 0;    ///< of those, points of this object
  int segments = 0;           ///< segments matched to this object
  /// Segments (matched to it or not) holding >= min_fraction of this object's points.
  int significant_segments = 0;
  /// correct / predicted (0 when no segment matched).
  double precision() const { return predicted ? static_cast<double>(correct) / predicted : 0.0; }
  /// correct / points.
  double recall() const { return points ? static_cast<double>(correct) / points : 0.0; }
  bool missed() const { return segments == 0; }
  /// Split over several segments (at least two significant ones).
  bool overSegmented() const { return significant_segments >= 2; }
};

/// The segmentation quality of a scene.
struct SceneSegmentationScore {
  std::vector<ObjectSegmentationScore> objects;  ///< one per ground-truth object, by id
  int segments = 0;                              ///< predicted segments
  int spurious_segments = 0;                     ///< segments matched to no object
  int under_segmented = 0;  ///< segments holding >= min_fraction of >= 2 objects' points
};

/// Scores `overlap`: each segment goes to its matched object (matchSegmentsToGroundTruth); an
/// object is over-segmented when >= 2 segments (matched to it or not) each hold at least
/// `min_fraction` of its points; a segment under-segments when it holds at least `min_fraction`
/// of the points of each of >= 2 objects.
SceneSegmentationScore scoreSegmentation(const SegmentOverlap& overlap, double min_fraction = 0.1);

}  // namespace cairn::eval
