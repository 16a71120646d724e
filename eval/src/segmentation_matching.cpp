#include "cairn/eval/segmentation_matching.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <unordered_map>

namespace cairn::eval {

SegmentOverlap computeSegmentOverlap(const std::vector<perception::ObjectPoints>& segments,
                                     const std::vector<perception::ObjectPoints>& ground_truth,
                                     double max_distance) {
  SegmentOverlap overlap;
  std::unordered_map<std::int64_t, int> pixel_to_object;
  pcl::PointCloud<pcl::PointXYZ>::Ptr gt_cloud(new pcl::PointCloud<pcl::PointXYZ>);
  std::vector<int> gt_id;  // object of each gt_cloud point
  for (const perception::ObjectPoints& o : ground_truth) {
    overlap.object_points[o.id] += o.points.size();
    for (std::size_t k = 0; k < o.points.size(); ++k) {
      if (k < o.pixel.size() && o.pixel[k] >= 0) pixel_to_object[o.pixel[k]] = o.id;
      if (!o.points[k].allFinite()) continue;
      gt_cloud->push_back(pcl::PointXYZ(o.points[k].x(), o.points[k].y(), o.points[k].z()));
      gt_id.push_back(o.id);
    }
  }
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  bool have_tree = false;
  const double max_sq = max_distance * max_distance;
  std::vector<int> index(1);
  std::vector<float> sq_distance(1);
  for (const perception::ObjectPoints& s : segments) {
    overlap.segment_points[s.id] += s.points.size();
    for (std::size_t k = 0; k < s.points.size(); ++k) {
      const std::int64_t pixel = k < s.pixel.size() ? s.pixel[k] : -1;
      int object = -1;
      if (pixel >= 0 && !pixel_to_object.empty()) {
        const auto it = pixel_to_object.find(pixel);
        if (it != pixel_to_object.end()) object = it->second;
      } else if (!gt_cloud->empty() && s.points[k].allFinite()) {
        if (!have_tree) {
          tree.setInputCloud(gt_cloud);
          have_tree = true;
        }
        const pcl::PointXYZ q(s.points[k].x(), s.points[k].y(), s.points[k].z());
        if (tree.nearestKSearch(q, 1, index, sq_distance) == 1 && sq_distance[0] <= max_sq) {
          object = gt_id[static_cast<std::size_t>(index[0])];
        }
      }
      if (object >= 0) ++overlap.shared[{s.id, object}];
    }
  }
  return overlap;
}

std::map<int, int> matchSegmentsToGroundTruth(const SegmentOverlap& overlap) {
  std::map<int, std::pair<std::size_t, int>> best;  // segment -> (shared, object)
  for (const auto& [key, count] : overlap.shared) {
    const auto [segment, object] = key;
    auto it = best.find(segment);
    // Keys iterate by (segment, object) ascending, so '>' keeps the lower id on ties.
    if (it == best.end() || count > it->second.first) best[segment] = {count, object};
  }
  std::map<int, int> match;
  for (const auto& [segment, b] : best) {
    if (b.first > 0) match[segment] = b.second;
  }
  return match;
}

std::map<int, int> matchSegmentsToGroundTruth(
    const std::vector<perception::ObjectPoints>& segments,
    const std::vector<perception::ObjectPoints>& ground_truth, double max_distance) {
  return matchSegmentsToGroundTruth(computeSegmentOverlap(segments, ground_truth, max_distance));
}

SceneSegmentationScore scoreSegmentation(const SegmentOverlap& overlap, double min_fraction) {
  const std::map<int, int> match = matchSegmentsToGroundTruth(overlap);
  SceneSegmentationScore score;
  score.segments = static_cast<int>(overlap.segment_points.size());
  std::map<int, ObjectSegmentationScore> objects;
  for (const auto& [id, points] : overlap.object_points) {
    ObjectSegmentationScore& o = objects[id];
    o.object_id = id;
    o.points = points;
  }
  for (const auto& [segment, points] : overlap.segment_points) {
    const auto m = match.find(segment);
    if (m == match.end()) {
      ++score.spurious_segments;
      continue;
    }
    ObjectSegmentationScore& o = objects[m->second];
    ++o.segments;
    o.predicted += points;
    const auto shared = overlap.shared.find({segment, m->second});
    if (shared != overlap.shared.end()) o.correct += shared->second;
  }
  std::map<int, int> significant_objects_of_segment;
  for (const auto& [key, count] : overlap.shared) {
    const auto [segment, object] = key;
    const auto it = objects.find(object);
    if (it == objects.end() || it->second.points == 0) continue;
    if (static_cast<double>(count) >= min_fraction * static_cast<double>(it->second.points)) {
      ++it->second.significant_segments;
      ++significant_objects_of_segment[segment];
    }
  }
  for (const auto& [segment, count] : significant_objects_of_segment) {
    if (count >= 2) ++score.under_segmented;
  }
  for (auto& [id, o] : objects) score.objects.push_back(o);
  return score;
}

}  // namespace cairn::eval
