#pragma once
/// @file
/// The true world of a clearing trial: one `cairn synth` scene (NAME.json,
/// "cairn-synthetic-scene/1"): the settled true primitives in the world frame W (table z = 0,
/// +z up, metres), the camera pose X_WC and intrinsics the cloud was rendered with.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "cairn/core/scene.h"
#include "cairn/synthetic/camera.h"

namespace cairn::eval {

/// One true world.
struct TrialScene {
  std::string name;                                        ///< NAME (file stem)
  Scene scene_W;                                           ///< settled, world frame W
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();  ///< camera pose in W
  synthetic::CameraIntrinsics intrinsics;
  std::string category;  ///< the distinct structures, comma-separated ("" when not recorded)
};

/// Reads NAME.json of `cairn synth`.
/// @throws InputError naming the file when it cannot be read, is not "cairn-synthetic-scene/1",
///         or a field is missing or unusable.
TrialScene loadTrialScene(const std::string& json_path);

/// Every NAME.json of format "cairn-synthetic-scene/1" directly in `dir`, sorted by name.
/// @throws InputError when `dir` is not a directory or holds no such scene.
std::vector<TrialScene> loadTrialScenes(const std::string& dir);

}  // namespace cairn::eval
