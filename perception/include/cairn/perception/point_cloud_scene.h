#pragma once
/// @file
/// A labelled point cloud of a table-top scene, as read from a PCD file or a DDS cloud.
/// PCL types never appear here: points are plain Eigen vectors in the camera frame C
/// (x right, y down, z forward), metres.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "cairn/core/point_cloud.h"
#include "cairn/core/primitive.h"
#include "cairn/core/table.h"

namespace cairn::perception {
using cairn::toString;  // core's overloads stay visible beside this library's

/// How per-point labels map to the table and objects.
enum class LabelScheme {
  kMosd,   ///< 0 no data, 1..9 table, >= 20: object id = label / 10 (parts merged)
  kPlain,  ///< 0 unlabelled, every other label one object (id = label); table found by RANSAC
  kNone,   ///< no labels: the cloud is segmented by perception (see segmentation)
};
const char* toString(LabelScheme scheme);
/// @throws InputError for an unknown name ("mosd", "plain", "none").
LabelScheme labelSchemeFromString(const std::string& name);

/// The points of one object (finite points only), with the raw label(s) merged into it.
struct ObjectPoints {
  int id = 0;                           ///< object id (mOSD: label / 10)
  std::vector<Eigen::Vector3f> points;  ///< m, frame C
  std::vector<std::int64_t> pixel;      ///< index into the organized cloud, or -1
};

/// A scene split into the table's points and the objects' points, with the fitted table.
struct PointCloudScene {
  std::string source;                         ///< file name or topic, for messages
  PointCloud cloud;                           ///< the full cloud as read
  std::vector<Eigen::Vector3f> table_points;  ///< finite table points, frame C
  std::vector<ObjectPoints> objects;          ///< sorted by id
  Table table;                                ///< fitted plane, normal towards the objects
  /// m/s^2, frame C (the camera: x right, y down, z forward). The loaders set it (their option or
  /// gravityFromTable(table)); the default, defaultGravity(), matches the default table.
  Eigen::Vector3d gravity = defaultGravity();
};

}  // namespace cairn::perception
