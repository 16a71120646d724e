#pragma once
/// @file
/// Turning a labelled point cloud into a PointCloudScene: label scheme, table fit, gravity.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "cairn/perception/point_cloud_scene.h"
#include "cairn/perception/segmentation.h"
#include "cairn/perception/table_fitter.h"

namespace cairn::perception {

/// Options of loadScene / makeScene.
struct SceneLoadOptions {
  LabelScheme labels = LabelScheme::kMosd;  ///< how labels map to table and objects
  /// Gravity in the cloud's frame, m/s^2 (finite, non-zero). Unset: 9.81 m/s^2 against the
  /// table's upward normal.
  std::optional<Eigen::Vector3d> gravity;
  TableFitOptions table;  ///< the table plane fit (all schemes)
  /// kMosd only: the table is not fitted, this one (frame C, usable: Table::problem() empty) is
  /// the scene's table; the table points are still the labelled ones. Re-perception keeps the
  /// previous step's table this way when its points still lie on it
  /// (cairn/pipeline/reperception.h). Unset: the table is fitted.
  std::optional<Table> given_table;
  /// kNone: how the cloud is segmented; its `table` member is replaced by `table` above.
  SegmentationOptions segmentation;
  /// Objects with fewer finite points are still returned (perception marks them unfit later);
  /// the report lists them. >= 0.
  int min_object_points = 50;

  /// True when usable; otherwise false with the reason in `*why` (if not null).
  bool isValid(std::string* why) const;
};

/// What loading noticed, besides the scene.
struct SceneLoadReport {
  std::vector<std::string> warnings;     ///< human-readable, one per problem
  std::size_t non_finite_points = 0;     ///< points dropped for NaN/inf coordinates
  std::size_t invalid_label_points = 0;  ///< mOSD: finite points with labels 10..19, ignored
  std::size_t unassigned_points = 0;     ///< finite points neither table nor object
  std::vector<int> small_objects;        ///< ids of objects below min_object_points
};

/// Reads `pcd_path` (readPcd) and builds the scene with makeScene (source = the path).
/// @throws InputError as readPcd and makeScene.
PointCloudScene loadScene(const std::string& pcd_path, const SceneLoadOptions& options,
                          SceneLoadReport* report = nullptr);

/// Builds the scene from `cloud` (frame C, m):
/// - kMosd: label 0 no data, 1..9 table, >= 20 object label/10 (parts merged); 10..19 are not
///   valid mOSD labels and are ignored with a warning. The table is fitted to the table points.
/// - kPlain: 0 unlabelled, every other label is one object (id = label). The table is the RANSAC
///   plane of the unlabelled points (of all points when the unlabelled ones hold no plane);
///   labelled points on that plane stay with their objects, and the table points / hull are the
///   unlabelled points on it.
/// - kNone: the cloud is segmented by segmentScene (segmentation.h) with options.segmentation;
///   labels in the cloud are ignored. Objects get ids 2, 3, ...
/// Non-finite points are dropped; objects are sorted by id, ObjectPoints::pixel holds the index
/// into an organized cloud (-1 for unorganized clouds). Gravity is `options.gravity` or
/// gravityFromTable(table). `report`, when given, receives warnings and counts.
/// @throws InputError "<source>: <problem>" for invalid options, an inconsistent cloud (sizes),
///         missing labels for kMosd/kPlain, labels that do not fit an object id (> 2^31-1), no
///         table, nothing above the table (kNone), or a non-finite / zero gravity. A scene without
///         objects is returned (warning).
PointCloudScene makeScene(PointCloud cloud, std::string source, const SceneLoadOptions& options,
                          SceneLoadReport* report = nullptr);

}  // namespace cairn::perception
