#pragma once
// Test helper: a hand-built scene rendered by the synthetic Kinect and fitted, the input of the
// rendered-scene tests of the support graph.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <utility>

#include "cairn/core/random.h"
#include "cairn/core/scene.h"
#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/renderer.h"

namespace cairn::testing {

/// `scene_W` (world frame, z up) rendered from the camera pose X_WC with the default intrinsics
/// and noise, the noise drawn from Rng(render_seed); its objects taken from the renderer's
/// labels (cloud name `name`) and fitted with the default fitter options at seed `fit_seed`.
inline perception::ProbabilisticScene renderAndFit(const Scene& scene_W,
                                                   const Eigen::Isometry3d& X_WC,
                                                   std::uint64_t render_seed,
                                                   const std::string& name,
                                                   std::uint64_t fit_seed = 3) {
  Rng rng(render_seed);
  PointCloud cloud = synthetic::renderScene(scene_W, X_WC, synthetic::CameraIntrinsics{},
                                            synthetic::RenderOptions{}, rng);
  const perception::PointCloudScene scene =
      perception::makeScene(std::move(cloud), name, perception::SceneLoadOptions{});
  perception::FitterOptions fit;
  fit.seed = fit_seed;
  return perception::fitScene(scene, fit);
}

}  // namespace cairn::testing
