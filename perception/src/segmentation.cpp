#include "cairn/perception/segmentation.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "cairn/core/error.h"

namespace cairn::perception {

const char* toString(SegmentationMethod method) {
  switch (method) {
    case SegmentationMethod::kLccp:
      return "lccp";
    case SegmentationMethod::kEuclidean:
      return "euclidean";
  }
  return "?";
}

SegmentationMethod segmentationMethodFromString(const std::string& name) {
  if (name == "lccp") return SegmentationMethod::kLccp;
  if (name == "euclidean") return SegmentationMethod::kEuclidean;
  throw InputError("unknown segmentation method '" + name + "' (expected lccp or euclidean)");
}

bool SegmentationOptions::isValid(std::string* why) const {
  auto bad = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
  std::string table_why;
  if (!table.isValid(&table_why)) return bad(table_why);
  if (!positive(min_height)) return bad("segmentation min_height must be > 0 m");
  if (!(std::isfinite(max_height) && max_height > min_height)) {
    return bad("segmentation max_height must be > min_height");
  }
  if (!non_negative(hull_margin)) return bad("segmentation hull_margin must be >= 0 m");
  if (min_segment_points < 1) return bad("segmentation min_segment_points must be >= 1");
  if (!positive(voxel_resolution)) return bad("voxel_resolution must be > 0 m");
  if (!(std::isfinite(seed_resolution) && seed_resolution > voxel_resolution)) {
    return bad("seed_resolution must be larger than voxel_resolution");
  }
  if (!non_negative(color_importance) || !non_negative(spatial_importance) ||
      !non_negative(normal_importance)) {
    return bad("supervoxel importances must be >= 0");
  }
  if (!(std::isfinite(concavity_tolerance_deg) && concavity_tolerance_deg >= 0 &&
        concavity_tolerance_deg < 90)) {
    return bad("concavity_tolerance_deg must be in [0, 90)");
  }
  if (!non_negative(smoothness_threshold)) return bad("smoothness_threshold must be >= 0");
  if (min_supervoxels < 0) return bad("min_supervoxels must be >= 0");
  if (!positive(cluster_tolerance)) return bad("cluster_tolerance must be > 0 m");
  return true;
}

namespace {

[[noreturn]] void fail(const std::string& source, const std::string& problem) {
  throw InputError(source + ": " + problem);
}

// Segments as lists of indices into `points`, by LCCP over supervoxels.
std::vector<std::vector<int>> lccpSegments(const std::vector<Eigen::Vector3f>& points,
                                           const std::vector<std::uint32_t>& colors,
                                           const SegmentationOptions& o,
                                           SegmentationReport& report) {
  using PointT = pcl::PointXYZRGBA;
  pcl::PointCloud<PointT>::Ptr cloud(new pcl::PointCloud<PointT>);
  cloud->reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    PointT q;
    q.x = points[i].x();
    q.y = points[i].y();
    q.z = points[i].z();
    q.rgba = 0xFF000000u | (colors.empty() ? 0u : colors[i]);
    cloud->push_back(q);
  }
  pcl::SupervoxelClustering<PointT> super(static_cast<float>(o.voxel_resolution),
                                          static_cast<float>(o.seed_resolution));
  // The selected points are an unorganized subset: plain Euclidean voxels.
  super.setUseSingleCameraTransform(false);
  super.setInputCloud(cloud);
  super.setColorImportance(static_cast<float>(o.color_importance));
  super.setSpatialImportance(static_cast<float>(o.spatial_importance));
  super.setNormalImportance(static_cast<float>(o.normal_importance));
  std::map<std::uint32_t, pcl::Supervoxel<PointT>::Ptr> supervoxels;
  super.extract(supervoxels);
  report.supervoxels = supervoxels.size();
  if (supervoxels.empty()) return {};
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  super.getSupervoxelAdjacency(adjacency);

  pcl::LCCPSegmentation<PointT> lccp;
  lccp.setConcavityToleranceThreshold(static_cast<float>(o.concavity_tolerance_deg));
  lccp.setSanityCheck(o.sanity_criterion);
  lccp.setSmoothnessCheck(o.smoothness_threshold > 0, static_cast<float>(o.voxel_resolution),
                          static_cast<float>(o.seed_resolution),
                          static_cast<float>(o.smoothness_threshold));
  lccp.setKFactor(o.extended_convexity ? 1u : 0u);
  lccp.setInputSupervoxels(supervoxels, adjacency);
  lccp.setMinSegmentSize(static_cast<std::uint32_t>(o.min_supervoxels));
  lccp.segment();

  const pcl::PointCloud<pcl::PointXYZL>::Ptr labeled = super.getLabeledCloud();
  lccp.relabelCloud(*labeled);
  std::map<std::uint32_t, std::vector<int>> by_label;
  const std::size_t n = std::min<std::size_t>(labeled->size(), points.size());
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t label = (*labeled)[i].label;
    if (label != 0) by_label[label].push_back(static_cast<int>(i));  // 0: in no supervoxel
  }
  std::vector<std::vector<int>> segments;
  segments.reserve(by_label.size());
  for (auto& [label, indices] : by_label) segments.push_back(std::move(indices));
  return segments;
}

std::vector<std::vector<int>> euclideanSegments(const std::vector<Eigen::Vector3f>& points,
                                                const SegmentationOptions& o) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(points.size());
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(o.cluster_tolerance);
  ec.setMinClusterSize(1);
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  ec.extract(clusters);
  std::vector<std::vector<int>> segments;
  segments.reserve(clusters.size());
  for (auto& c : clusters) segments.emplace_back(c.indices.begin(), c.indices.end());
  return segments;
}

}  // namespace

PointCloudScene segmentScene(PointCloud cloud, std::string source,
                             const SegmentationOptions& options, SegmentationReport* report_out) {
  std::string why;
  if (!options.isValid(&why)) fail(source, "segmentation options: " + why);
  const std::size_t n = cloud.points.size();
  if (n == 0) fail(source, "the cloud has no points");
  if (static_cast<std::uint64_t>(cloud.width) * cloud.height != n) {
    fail(source, "width*height = " + std::to_string(cloud.width) + "*" +
                     std::to_string(cloud.height) + " does not match " + std::to_string(n) +
                     " points");
  }
  if (!cloud.colors.empty() && cloud.colors.size() != n) {
    fail(source,
         std::to_string(cloud.colors.size()) + " colors for " + std::to_string(n) + " points");
  }
  SegmentationReport report;

  std::vector<int> finite_index;  // finite point k is cloud point finite_index[k]
  std::vector<Eigen::Vector3f> finite;
  finite_index.reserve(n);
  finite.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (cloud.points[i].allFinite()) {
      finite_index.push_back(static_cast<int>(i));
      finite.push_back(cloud.points[i]);
    }
  }
  if (finite.empty()) fail(source, "no finite point");

  TableFit fit;
  try {
    fit = fitTablePlane(finite, {}, options.table);
  } catch (const InputError& e) {
    fail(source, e.what());
  }
  report.table_inliers = fit.inliers.size();

  // The points above the table, inside its hull.
  std::vector<char> on_table(finite.size(), 0);
  for (int k : fit.inliers) on_table[k] = 1;
  std::vector<int> selected;  // cloud indices
  std::vector<Eigen::Vector3f> above;
  std::vector<std::uint32_t> above_colors;
  for (std::size_t k = 0; k < finite.size(); ++k) {
    if (on_table[k]) continue;
    const Eigen::Vector3d p = finite[k].cast<double>();
    const double h = fit.table.height(p);
    if (h <= options.min_height || h > options.max_height) continue;
    if (!fit.table.containsProjection(p, options.hull_margin)) continue;
    selected.push_back(finite_index[k]);
    above.push_back(finite[k]);
    if (!cloud.colors.empty()) above_colors.push_back(cloud.colors[finite_index[k]]);
  }
  report.points_above = above.size();
  if (above.size() < static_cast<std::size_t>(options.min_segment_points)) {
    fail(source, "no object above the table: " + std::to_string(above.size()) + " points lie " +
                     std::to_string(options.min_height) + " to " +
                     std::to_string(options.max_height) +
                     " m above it inside its extent, fewer than min_segment_points = " +
                     std::to_string(options.min_segment_points));
  }

  std::vector<std::vector<int>> segments = options.method == SegmentationMethod::kLccp
                                               ? lccpSegments(above, above_colors, options, report)
                                               : euclideanSegments(above, options);
  report.raw_segments = segments.size();
  std::vector<std::vector<int>> kept;
  for (auto& s : segments) {
    if (s.size() >= static_cast<std::size_t>(options.min_segment_points)) {
      for (int& i : s) i = selected[i];  // to cloud indices
      std::sort(s.begin(), s.end());
      kept.push_back(std::move(s));
    }
  }
  report.dropped_segments = segments.size() - kept.size();
  if (kept.empty()) {
    fail(source, "no object above the table: the " + std::to_string(above.size()) +
                     " points above it form no segment of at least " +
                     std::to_string(options.min_segment_points) + " points");
  }
  std::sort(kept.begin(), kept.end(),
            [](const std::vector<int>& a, const std::vector<int>& b) { return a[0] < b[0]; });

  PointCloudScene scene;
  scene.source = std::move(source);
  scene.table = fit.table;
  scene.table_points.reserve(fit.inliers.size());
  for (int k : fit.inliers) scene.table_points.push_back(finite[k]);
  const bool organized = cloud.isOrganized();
  int id = 2;
  for (const auto& s : kept) {
    ObjectPoints o;
    o.id = id++;
    o.points.reserve(s.size());
    o.pixel.reserve(s.size());
    for (int i : s) {
      o.points.push_back(cloud.points[i]);
      o.pixel.push_back(organized ? i : -1);
    }
    scene.objects.push_back(std::move(o));
  }
  scene.gravity = gravityFromTable(scene.table);
  scene.cloud = std::move(cloud);
  if (report_out) *report_out = report;
  return scene;
}

}  // namespace cairn::perception
