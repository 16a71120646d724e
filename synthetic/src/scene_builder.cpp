#include "cairn/synthetic/scene_builder.h"

#include <cmath>

#include "cairn/core/error.h"

namespace cairn::synthetic {
namespace {

void requirePositive(double value, const std::string& what) {
  throwInputErrorUnless(std::isfinite(value) && value > 0.0,
                        "SceneBuilder: " + what + " must be positive and finite");
}

}  // namespace

Eigen::Isometry3d poseXYZYaw(const Eigen::Vector3d& position, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = position;
  return X;
}

SceneBuilder::SceneBuilder(double length, double width) {
  requirePositive(length, "table length");
  requirePositive(width, "table width");
  scene_.table.normal = Eigen::Vector3d::UnitZ();
  scene_.table.offset = 0.0;
  const double hx = 0.5 * length, hy = 0.5 * width;
  scene_.table.hull = {Eigen::Vector3d(-hx, -hy, 0), Eigen::Vector3d(hx, -hy, 0),
                       Eigen::Vector3d(hx, hy, 0), Eigen::Vector3d(-hx, hy, 0)};
  scene_.gravity = defaultGravity();
}

int SceneBuilder::add(const Primitive& primitive) {
  const int id = next_id_++;
  scene_.objects.push_back(SceneObject{id, primitive});
  return id;
}

int SceneBuilder::addBox(const Eigen::Vector3d& size, const Eigen::Isometry3d& X_WB) {
  for (int i = 0; i < 3; ++i) requirePositive(size[i], "box size");
  Box box;
  box.center = X_WB.translation();
  box.R_CB = Eigen::Quaterniond(X_WB.linear()).normalized();
  box.size = size;
  return add(box);
}

int SceneBuilder::addCylinder(double radius, double height, const Eigen::Isometry3d& X_WY) {
  requirePositive(radius, "cylinder radius");
  requirePositive(height, "cylinder height");
  Cylinder cylinder;
  cylinder.center = X_WY.translation();
  cylinder.axis = X_WY.linear().col(2).normalized();
  cylinder.radius = radius;
  cylinder.height = height;
  return add(cylinder);
}

int SceneBuilder::addSphere(double radius, const Eigen::Vector3d& center_W) {
  requirePositive(radius, "sphere radius");
  throwInputErrorUnless(center_W.allFinite(), "SceneBuilder: sphere centre must be finite");
  Sphere sphere;
  sphere.center = center_W;
  sphere.radius = radius;
  return add(sphere);
}

int SceneBuilder::addBoxOnTable(const Eigen::Vector3d& size, double x, double y, double yaw) {
  return addBox(size, poseXYZYaw(Eigen::Vector3d(x, y, 0.5 * size.z()), yaw));
}

int SceneBuilder::addUprightCylinderOnTable(double radius, double height, double x, double y) {
  return addCylinder(radius, height, poseXYZYaw(Eigen::Vector3d(x, y, 0.5 * height), 0.0));
}

int SceneBuilder::addLyingCylinderOnTable(double radius, double height, double x, double y,
                                          double yaw) {
  // Local z (the axis) turned onto (cos yaw, sin yaw, 0).
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.5 * 3.14159265358979323846, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, radius);
  return addCylinder(radius, height, X);
}

int SceneBuilder::addSphereOnTable(double radius, double x, double y) {
  return addSphere(radius, Eigen::Vector3d(x, y, radius));
}

double SceneBuilder::topOf(int id) const {
  const int index = scene_.indexOf(id);
  throwInputErrorUnless(index >= 0, "SceneBuilder: unknown object id " + std::to_string(id));
  return scene_.objects[static_cast<std::size_t>(index)].primitive.bounds().max().z();
}

int SceneBuilder::addBoxOn(int support_id, const Eigen::Vector3d& size, double dx, double dy,
                           double yaw) {
  const double top = topOf(support_id);
  const Eigen::Vector3d c =
      scene_.objects[static_cast<std::size_t>(scene_.indexOf(support_id))].primitive.center();
  return addBox(size,
                poseXYZYaw(Eigen::Vector3d(c.x() + dx, c.y() + dy, top + 0.5 * size.z()), yaw));
}

int SceneBuilder::addUprightCylinderOn(int support_id, double radius, double height, double dx,
                                       double dy) {
  const double top = topOf(support_id);
  const Eigen::Vector3d c =
      scene_.objects[static_cast<std::size_t>(scene_.indexOf(support_id))].primitive.center();
  return addCylinder(radius, height,
                     poseXYZYaw(Eigen::Vector3d(c.x() + dx, c.y() + dy, top + 0.5 * height), 0.0));
}

}  // namespace cairn::synthetic
