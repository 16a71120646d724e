#include "cairn/perception/scene_loader.h"

#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "cairn/core/error.h"
#include "cairn/perception/pcd_io.h"

namespace cairn::perception {

bool SceneLoadOptions::isValid(std::string* why) const {
  std::string table_why;
  if (!table.isValid(&table_why)) {
    if (why) *why = table_why;
    return false;
  }
  if (gravity && !(gravity->allFinite() && gravity->norm() > 0)) {
    if (why) *why = "gravity must be a finite, non-zero vector";
    return false;
  }
  std::string segmentation_why;
  if (labels == LabelScheme::kNone && !segmentation.isValid(&segmentation_why)) {
    if (why) *why = segmentation_why;
    return false;
  }
  if (min_object_points < 0) {
    if (why) *why = "min_object_points must be >= 0";
    return false;
  }
  if (given_table) {
    if (labels != LabelScheme::kMosd) {
      if (why) {
        *why = "given_table needs the mosd label scheme (the others fit the table to choose its "
               "points)";
      }
      return false;
    }
    const std::string table_problem = given_table->problem();
    if (!table_problem.empty()) {
      if (why) *why = "given_table: " + table_problem;
      return false;
    }
  }
  return true;
}

namespace {

[[noreturn]] void fail(const std::string& source, const std::string& problem) {
  throw InputError(source + ": " + problem);
}

void warn(SceneLoadReport& report, const std::string& source, const std::string& message) {
  report.warnings.push_back(source + ": " + message);
}

void checkCloud(const PointCloud& cloud, const std::string& source) {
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
  if (!cloud.labels.empty() && cloud.labels.size() != n) {
    fail(source,
         std::to_string(cloud.labels.size()) + " labels for " + std::to_string(n) + " points");
  }
}

// Object points keyed by id, in point order.
using ObjectMap = std::map<int, ObjectPoints>;

// Adds points to an ObjectMap; consecutive points of one object (the usual case: an object's
// pixels are runs of a row) skip the map lookup.
class ObjectCollector {
 public:
  explicit ObjectCollector(ObjectMap& objects) : objects_(objects) {}

  void add(int id, const Eigen::Vector3f& p, std::int64_t pixel) {
    if (last_ == nullptr || last_->id != id) {
      last_ = &objects_[id];  // std::map: references stay valid as objects are added
      last_->id = id;
    }
    last_->points.push_back(p);
    last_->pixel.push_back(pixel);
  }

 private:
  ObjectMap& objects_;
  ObjectPoints* last_ = nullptr;
};

std::vector<Eigen::Vector3f> allObjectPoints(const ObjectMap& objects) {
  std::vector<Eigen::Vector3f> all;
  for (const auto& [id, o] : objects) all.insert(all.end(), o.points.begin(), o.points.end());
  return all;
}

}  // namespace

PointCloudScene makeScene(PointCloud cloud, std::string source, const SceneLoadOptions& options,
                          SceneLoadReport* report_out) {
  std::string why;
  if (!options.isValid(&why)) fail(source, "scene options: " + why);
  checkCloud(cloud, source);
  if (options.labels == LabelScheme::kNone) {
    SegmentationOptions segmentation = options.segmentation;
    segmentation.table = options.table;
    SceneLoadReport report;
    for (const auto& p : cloud.points) report.non_finite_points += !p.allFinite();
    PointCloudScene scene = segmentScene(std::move(cloud), std::move(source), segmentation);
    if (options.gravity) scene.gravity = *options.gravity;
    for (const ObjectPoints& o : scene.objects) {
      if (o.points.size() < static_cast<std::size_t>(options.min_object_points)) {
        report.small_objects.push_back(o.id);
      }
    }
    if (report_out) *report_out = std::move(report);
    return scene;
  }
  if (cloud.labels.empty()) {
    fail(source, std::string("label scheme '") + toString(options.labels) +
                     "' needs a label field, the cloud has none (use --labels none)");
  }
  SceneLoadReport report;
  const bool organized = cloud.isOrganized();
  const std::size_t n = cloud.points.size();

  PointCloudScene scene;
  scene.source = source;
  ObjectMap objects;
  ObjectCollector collect(objects);
  std::vector<Eigen::Vector3f> unlabelled;  // kPlain: candidate table points
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!p.allFinite()) {
      ++report.non_finite_points;
      continue;
    }
    const std::uint32_t label = cloud.labels[i];
    const std::int64_t pixel = organized ? static_cast<std::int64_t>(i) : -1;
    if (options.labels == LabelScheme::kMosd) {
      if (label == 0) {
        ++report.unassigned_points;
      } else if (label < 10) {
        scene.table_points.push_back(p);
      } else if (label < 20) {
        ++report.invalid_label_points;
      } else {
        collect.add(static_cast<int>(label / 10), p, pixel);
      }
    } else {  // kPlain
      if (label == 0) {
        unlabelled.push_back(p);
      } else {
        if (label > static_cast<std::uint32_t>(std::numeric_limits<int>::max())) {
          fail(source, "label " + std::to_string(label) + " does not fit an object id");
        }
        collect.add(static_cast<int>(label), p, pixel);
      }
    }
  }
  if (report.non_finite_points == n) fail(source, "no finite point");
  if (report.invalid_label_points > 0) {
    warn(report, source,
         std::to_string(report.invalid_label_points) +
             " points have labels 10..19, which the mOSD scheme does not define; ignored");
  }

  const std::vector<Eigen::Vector3f> object_points = allObjectPoints(objects);
  if (options.labels == LabelScheme::kMosd) {
    try {
      scene.table = options.given_table
                        ? *options.given_table
                        : fitTable(scene.table_points, object_points, options.table);
    } catch (const InputError& e) {
      fail(source, std::string(e.what()) + " (mOSD table labels 1..9)");
    }
  } else {
    bool fitted = false;
    if (unlabelled.size() >= static_cast<std::size_t>(options.table.min_inliers)) {
      try {
        const TableFit fit = fitTablePlane(unlabelled, object_points, options.table);
        scene.table = fit.table;
        scene.table_points.reserve(fit.inliers.size());
        for (int i : fit.inliers) scene.table_points.push_back(unlabelled[i]);
        report.unassigned_points += unlabelled.size() - fit.inliers.size();
        fitted = true;
      } catch (const InputError&) {
        // fall back to all points below
      }
    }
    if (!fitted) {
      std::vector<Eigen::Vector3f> all = unlabelled;
      all.insert(all.end(), object_points.begin(), object_points.end());
      TableFit fit;
      try {
        fit = fitTablePlane(all, object_points, options.table);
      } catch (const InputError& e) {
        fail(source, e.what());
      }
      warn(report, source,
           "the unlabelled points hold no table plane; the plane was fitted to all points");
      scene.table = fit.table;
      // Only unlabelled points on the plane are table; labelled ones stay with their objects.
      for (int i : fit.inliers) {
        if (static_cast<std::size_t>(i) < unlabelled.size()) {
          scene.table_points.push_back(unlabelled[i]);
        }
      }
      report.unassigned_points += unlabelled.size() - scene.table_points.size();
      scene.table.hull = projectedConvexHull(scene.table, scene.table_points);
      if (scene.table.hull.size() < 3) {
        scene.table.hull.clear();
        warn(report, source, "no unlabelled point lies on the table plane: its extent is unknown");
      }
    }
  }

  for (auto& [id, o] : objects) {
    if (o.points.size() < static_cast<std::size_t>(options.min_object_points)) {
      report.small_objects.push_back(id);
      warn(report, source,
           "object " + std::to_string(id) + " has only " + std::to_string(o.points.size()) +
               " points (fewer than " + std::to_string(options.min_object_points) + ")");
    }
    scene.objects.push_back(std::move(o));
  }
  if (scene.objects.empty()) warn(report, source, "the scene has no objects");

  if (options.gravity) {
    scene.gravity = *options.gravity;
  } else {
    scene.gravity = gravityFromTable(scene.table);
  }
  if (!scene.gravity.allFinite() || !(scene.gravity.norm() > 0)) {
    fail(source, "gravity is not a finite, non-zero vector");
  }
  scene.cloud = std::move(cloud);
  if (report_out) *report_out = std::move(report);
  return scene;
}

PointCloudScene loadScene(const std::string& pcd_path, const SceneLoadOptions& options,
                          SceneLoadReport* report) {
  std::string why;
  if (!options.isValid(&why)) fail(pcd_path, "scene options: " + why);
  return makeScene(readPcd(pcd_path), pcd_path, options, report);
}

}  // namespace cairn::perception
