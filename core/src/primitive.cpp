#include "cairn/core/primitive.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cairn/core/error.h"

namespace cairn {
namespace {

constexpr double kUnitTolerance = 1e-6;

bool allFinite(const Eigen::VectorXd& v) { return v.allFinite(); }

// Box signed distance in the box frame (half extents h).
double boxDistanceLocal(const Eigen::Vector3d& p_B, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = p_B.cwiseAbs() - h;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

// Cylinder signed distance in 2-D coordinates: radial r >= 0, axial a.
double cylinderDistanceLocal(double r, double a, double radius, double half_height) {
  const double dr = r - radius;
  const double da = std::abs(a) - half_height;
  const double outside = std::hypot(std::max(dr, 0.0), std::max(da, 0.0));
  const double inside = std::min(std::max(dr, da), 0.0);
  return outside + inside;
}

// Any unit vector perpendicular to `axis`.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d other =
      std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return axis.cross(other).normalized();
}

}  // namespace

const char* toString(PrimitiveType type) {
  switch (type) {
    case PrimitiveType::kBox: return "box";
    case PrimitiveType::kCylinder: return "cylinder";
    case PrimitiveType::kSphere: return "sphere";
  }
  return "unknown";
}

std::optional<PrimitiveType> primitiveTypeFromString(std::string_view name) {
  if (name == "box") return PrimitiveType::kBox;
  if (name == "cylinder") return PrimitiveType::kCylinder;
  if (name == "sphere") return PrimitiveType::kSphere;
  return std::nullopt;
}

int stateDimension(PrimitiveType type) {
  switch (type) {
    case PrimitiveType::kBox: return 10;
    case PrimitiveType::kCylinder: return 8;
    case PrimitiveType::kSphere: return 4;
  }
  return 0;
}

Eigen::Vector3d Primitive::center() const {
  return std::visit([](const auto& s) { return s.center; }, shape_);
}

double Primitive::volume() const {
  if (const Box* b = box()) return b->size.prod();
  if (const Cylinder* c = cylinder()) return M_PI * c->radius * c->radius * c->height;
  const Sphere* s = sphere();
  return 4.0 / 3.0 * M_PI * s->radius * s->radius * s->radius;
}

Eigen::AlignedBox3d Primitive::bounds() const {
  if (const Box* b = box()) {
    const Eigen::Matrix3d R = b->R_CB.toRotationMatrix();
    const Eigen::Vector3d half = R.cwiseAbs() * (0.5 * b->size);
    return {b->center - half, b->center + half};
  }
  if (const Cylinder* c = cylinder()) {
    const Eigen::Vector3d& a = c->axis;
    // Extent of a disc of radius r with normal a along coordinate i: r * sqrt(1 - a_i^2).
    Eigen::Vector3d half;
    for (int i = 0; i < 3; ++i) {
      half[i] = 0.5 * c->height * std::abs(a[i]) +
                c->radius * std::sqrt(std::max(0.0, 1.0 - a[i] * a[i]));
    }
    return {c->center - half, c->center + half};
  }
  const Sphere* s = sphere();
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(s->radius);
  return {s->center - r, s->center + r};
}

double Primitive::signedDistance(const Eigen::Vector3d& p) const {
  if (const Box* b = box()) {
    const Eigen::Vector3d p_B = b->R_CB.conjugate() * (p - b->center);
    return boxDistanceLocal(p_B, 0.5 * b->size);
  }
  if (const Cylinder* c = cylinder()) {
    const Eigen::Vector3d d = p - c->center;
    const double a = d.dot(c->axis);
    const double r = (d - a * c->axis).norm();
    return cylinderDistanceLocal(r, a, c->radius, 0.5 * c->height);
  }
  const Sphere* s = sphere();
  return (p - s->center).norm() - s->radius;
}

Eigen::Vector3d Primitive::surfaceNormal(const Eigen::Vector3d& p) const {
  if (const Box* b = box()) {
    const Eigen::Vector3d p_B = b->R_CB.conjugate() * (p - b->center);
    const Eigen::Vector3d h = 0.5 * b->size;
    const Eigen::Vector3d q = p_B.cwiseAbs() - h;
    Eigen::Vector3d n_B = Eigen::Vector3d::Zero();
    if (q.maxCoeff() > 0.0) {
      // Outside: direction from the nearest box point.
      const Eigen::Vector3d nearest = p_B.cwiseMax(-h).cwiseMin(h);
      n_B = p_B - nearest;
      if (n_B.norm() < 1e-15) n_B = Eigen::Vector3d::UnitZ();
    } else {
      int i;
      q.maxCoeff(&i);
      n_B[i] = p_B[i] >= 0.0 ? 1.0 : -1.0;
    }
    return (b->R_CB * n_B).normalized();
  }
  if (const Cylinder* c = cylinder()) {
    const Eigen::Vector3d d = p - c->center;
    const double a = d.dot(c->axis);
    Eigen::Vector3d radial = d - a * c->axis;
    const double r = radial.norm();
    radial = r > 1e-12 ? Eigen::Vector3d(radial / r) : perpendicular(c->axis);
    const Eigen::Vector3d cap = (a >= 0.0 ? 1.0 : -1.0) * c->axis;
    const double dr = r - c->radius;
    const double da = std::abs(a) - 0.5 * c->height;
    if (dr > 0.0 && da > 0.0) return (dr * radial + da * cap).normalized();
    return dr > da ? radial : cap;
  }
  const Sphere* s = sphere();
  const Eigen::Vector3d d = p - s->center;
  return d.norm() > 1e-12 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitZ();
}

Primitive Primitive::transformed(const Eigen::Isometry3d& X) const {
  if (const Box* b = box()) {
    Box out = *b;
    out.center = X * b->center;
    out.R_CB = Eigen::Quaterniond(X.rotation() * b->R_CB.toRotationMatrix()).normalized();
    return out;
  }
  if (const Cylinder* c = cylinder()) {
    Cylinder out = *c;
    out.center = X * c->center;
    out.axis = (X.rotation() * c->axis).normalized();
    return out;
  }
  Sphere out = *sphere();
  out.center = X * out.center;
  return out;
}

Eigen::VectorXd Primitive::state() const {
  Eigen::VectorXd s(stateDimension(type()));
  if (const Box* b = box()) {
    s << b->center, b->R_CB.w(), b->R_CB.x(), b->R_CB.y(), b->R_CB.z(), b->size;
  } else if (const Cylinder* c = cylinder()) {
    s << c->center, c->axis, c->radius, c->height;
  } else {
    const Sphere* sp = sphere();
    s << sp->center, sp->radius;
  }
  return s;
}

Primitive Primitive::fromState(PrimitiveType type, const Eigen::VectorXd& state) {
  const int n = stateDimension(type);
  if (state.size() != n) {
    std::ostringstream msg;
    msg << toString(type) << " state has " << state.size() << " values, expected " << n;
    throw InputError(msg.str());
  }
  throwInputErrorUnless(allFinite(state),
                        [&] { return std::string(toString(type)) + " state is not finite"; });
  Primitive result;
  if (type == PrimitiveType::kBox) {
    Box b;
    b.center = state.segment<3>(0);
    Eigen::Quaterniond q(state[3], state[4], state[5], state[6]);
    throwInputErrorUnless(q.norm() > 1e-9, [] { return "box quaternion has zero norm"; });
    // Unit within round-off: kept as given, so that a written state reads back bit-exact.
    b.R_CB = std::abs(q.norm() - 1.0) > 1e-12 ? q.normalized() : q;
    b.size = state.segment<3>(7);
    result = b;
  } else if (type == PrimitiveType::kCylinder) {
    Cylinder c;
    c.center = state.segment<3>(0);
    const Eigen::Vector3d axis = state.segment<3>(3);
    throwInputErrorUnless(axis.norm() > 1e-9, [] { return "cylinder axis has zero norm"; });
    c.axis = std::abs(axis.norm() - 1.0) > 1e-12 ? Eigen::Vector3d(axis.normalized()) : axis;
    c.radius = state[6];
    c.height = state[7];
    result = c;
  } else {
    Sphere s;
    s.center = state.segment<3>(0);
    s.radius = state[3];
    result = s;
  }
  const std::string why = result.problem();
  throwInputErrorUnless(why.empty(), why);
  return result;
}

std::string Primitive::problem() const {
  // Checked for every object of every sampled scene: the state's values in place (no vector).
  bool finite = false;
  if (const Box* b = box()) {
    finite = b->center.allFinite() && b->R_CB.coeffs().allFinite() && b->size.allFinite();
  } else if (const Cylinder* c = cylinder()) {
    finite = c->center.allFinite() && c->axis.allFinite() && std::isfinite(c->radius) &&
             std::isfinite(c->height);
  } else {
    finite = sphere()->center.allFinite() && std::isfinite(sphere()->radius);
  }
  if (!finite) return std::string(toString(type())) + " has non-finite values";
  if (const Box* b = box()) {
    if (std::abs(b->R_CB.norm() - 1.0) > kUnitTolerance) return "box quaternion is not unit";
    if ((b->size.array() <= 0.0).any()) return "box has a non-positive edge length";
  } else if (const Cylinder* c = cylinder()) {
    if (std::abs(c->axis.norm() - 1.0) > kUnitTolerance) return "cylinder axis is not unit";
    if (c->radius <= 0.0 || c->height <= 0.0) return "cylinder has a non-positive size";
  } else if (sphere()->radius <= 0.0) {
    return "sphere has a non-positive radius";
  }
  return {};
}

}  // namespace cairn
