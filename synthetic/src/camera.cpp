#include "cairn/synthetic/camera.h"

#include <cmath>

#include "cairn/core/error.h"
#include "cairn/core/validation.h"

namespace cairn::synthetic {

bool CameraIntrinsics::isValid(std::string* why) const {
  if (!std::isfinite(fx) || !std::isfinite(fy) || fx <= 0.0 || fy <= 0.0) {
    return fail(why, "camera focal lengths fx, fy must be positive and finite");
  }
  if (!std::isfinite(cx) || !std::isfinite(cy)) {
    return fail(why, "camera principal point cx, cy must be finite");
  }
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    return fail(why, "camera image size must be between 1 and 16384 pixels per side");
  }
  return true;
}

Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W,
                         const Eigen::Vector3d& up_W) {
  throwInputErrorUnless(eye_W.allFinite() && target_W.allFinite() && up_W.allFinite(),
                        "lookAt: eye, target and up must be finite");
  const Eigen::Vector3d forward = target_W - eye_W;
  throwInputErrorUnless(forward.norm() > 1e-12, "lookAt: eye and target coincide");
  throwInputErrorUnless(up_W.norm() > 1e-12, "lookAt: the up vector is zero");
  const Eigen::Vector3d z = forward.normalized();
  Eigen::Vector3d up = up_W.normalized();
  if (z.cross(up).norm() < 1e-9) up = Eigen::Vector3d::UnitY();
  if (z.cross(up).norm() < 1e-9) up = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = -(up - up.dot(z) * z).normalized();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear().col(0) = x;
  X_WC.linear().col(1) = y;
  X_WC.linear().col(2) = z;
  X_WC.translation() = eye_W;
  return X_WC;
}

Scene transformScene(const Scene& scene_A, const Eigen::Isometry3d& X_BA) {
  const Eigen::Matrix3d R_BA = X_BA.linear();
  Scene scene_B = scene_A;  // keeps any other fields
  scene_B.gravity = R_BA * scene_A.gravity;
  scene_B.table.normal = R_BA * scene_A.table.normal;
  // n_A . p_A + d = 0 with p_A = X_AB p_B  =>  n_B . p_B + (d - n_B . t_BA) = 0.
  scene_B.table.offset = scene_A.table.offset - scene_B.table.normal.dot(X_BA.translation());
  for (Eigen::Vector3d& p : scene_B.table.hull) p = X_BA * p;
  for (SceneObject& object : scene_B.objects) object.primitive = object.primitive.transformed(X_BA);
  return scene_B;
}

}  // namespace cairn::synthetic
