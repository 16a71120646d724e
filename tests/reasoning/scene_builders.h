#pragma once
// Test helpers: hand-built primitive scenes in a z-up frame and rigid transforms of whole scenes.

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "cairn/core/scene.h"

namespace cairn::testing {

inline Box makeBox(const Eigen::Vector3d& center, const Eigen::Vector3d& size,
                   const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  Box b;
  b.center = center;
  b.size = size;
  b.R_CB = q.normalized();
  return b;
}

inline Cylinder makeCylinder(const Eigen::Vector3d& center, const Eigen::Vector3d& axis,
                             double radius, double height) {
  Cylinder c;
  c.center = center;
  c.axis = axis.normalized();
  c.radius = radius;
  c.height = height;
  return c;
}

inline Sphere makeSphere(const Eigen::Vector3d& center, double radius) {
  Sphere s;
  s.center = center;
  s.radius = radius;
  return s;
}

/// A scene with a horizontal table z = table_z (normal +z, square hull of half width
/// `half_width`, none if <= 0) and gravity -z.
inline Scene tableScene(double table_z = 0.0, double half_width = 1.0) {
  Scene s;
  s.table.normal = Eigen::Vector3d::UnitZ();
  s.table.offset = -table_z;
  if (half_width > 0.0) {
    const double w = half_width;
    s.table.hull = {{-w, -w, table_z}, {w, -w, table_z}, {w, w, table_z}, {-w, w, table_z}};
  }
  s.gravity = Eigen::Vector3d(0, 0, -9.81);
  return s;
}

inline void addObject(Scene* s, int id, const Primitive& p) { s->objects.push_back({id, p}); }

/// A board (2 cm x 20 cm x 30 cm, id 3) leaning at 20° against a wall-like box (id 2); its
/// lower edge on the table, its upper edge on the wall's face x = -0.05. Its centre of mass lies
/// outside its support polygon.
inline Scene leaningBoard() {
  Scene s = tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.15}, {0.1, 0.3, 0.3}));
  const double phi = 20.0 * M_PI / 180.0, t = 0.02, L = 0.3;
  const double cz = 0.5 * L * std::cos(phi) + 0.5 * t * std::sin(phi);
  const double cx = -0.05 - 0.5 * t * std::cos(phi) - 0.5 * L * std::sin(phi);
  addObject(&s, 3,
            makeBox({cx, 0, cz}, {t, 0.2, L},
                    Eigen::Quaterniond(Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitY()))));
  return s;
}

/// The whole scene moved by X (table, hull, gravity, objects).
inline Scene transformScene(const Scene& s, const Eigen::Isometry3d& X) {
  Scene out = s;
  const Eigen::Matrix3d R = X.rotation();
  out.table.normal = (R * s.table.normal).normalized();
  out.table.offset = s.table.offset - out.table.normal.dot(X.translation());
  for (auto& v : out.table.hull) v = X * v;
  out.gravity = R * s.gravity;
  for (auto& o : out.objects) o.primitive = o.primitive.transformed(X);
  return out;
}

/// A labelled rigid transform.
struct Frame {
  std::string name;
  Eigen::Isometry3d X;
};

/// Identity, a camera-like frame (z forward, y down, table tilted), and two generic frames.
inline std::vector<Frame> testFrames() {
  std::vector<Frame> frames;
  frames.push_back({"identity", Eigen::Isometry3d::Identity()});
  Eigen::Isometry3d cam = Eigen::Isometry3d::Identity();
  cam.linear() = (Eigen::AngleAxisd(-2.2, Eigen::Vector3d::UnitX())).toRotationMatrix();
  cam.translation() = Eigen::Vector3d(0.05, 0.2, 1.1);
  frames.push_back({"camera", cam});
  Eigen::Isometry3d g1 = Eigen::Isometry3d::Identity();
  g1.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  g1.translation() = Eigen::Vector3d(-0.3, 0.4, 2.0);
  frames.push_back({"generic1", g1});
  Eigen::Isometry3d g2 = Eigen::Isometry3d::Identity();
  g2.linear() =
      Eigen::AngleAxisd(2.9, Eigen::Vector3d(-0.2, 1, 0.4).normalized()).toRotationMatrix();
  g2.translation() = Eigen::Vector3d(1.5, -0.7, 0.3);
  frames.push_back({"generic2", g2});
  return frames;
}

}  // namespace cairn::testing
