#include "narrow_phase.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <vector>

namespace cairn::reasoning::detail {
namespace {

using Kind = ConvexBody::Kind;

double sgn(double x) { return x >= 0.0 ? 1.0 : -1.0; }

// Sphere s against box/cylinder/sphere o; normal from o into s.
Separation sphereAgainst(const ConvexBody& o, const ConvexBody& s) {
  const Eigen::Vector3d& c = s.center;
  Separation out;
  out.exact = true;
  if (o.kind == Kind::kSphere) {
    const Eigen::Vector3d d = c - o.center;
    const double n = d.norm();
    out.normal = n > 1e-12 ? Eigen::Vector3d(d / n) : Eigen::Vector3d::UnitZ();
    out.distance = n - o.radius - s.radius;
    out.has_witness = true;
    out.witness_a = o.center + o.radius * out.normal;
    out.witness_b = c - s.radius * out.normal;
    return out;
  }
  if (o.kind == Kind::kBox) {
    const Eigen::Vector3d p = o.R.transpose() * (c - o.center);
    const Eigen::Vector3d q = p.cwiseMax(-o.half).cwiseMin(o.half);
    if ((p - q).norm() > 1e-12) {
      const Eigen::Vector3d diff = o.R * (p - q);
      const double dist = diff.norm();
      out.normal = diff / dist;
      out.distance = dist - s.radius;
    } else {
      int k = 0;
      (o.half - p.cwiseAbs()).minCoeff(&k);
      out.normal = sgn(p[k]) * o.R.col(k);
      out.distance = -(o.half[k] - std::abs(p[k])) - s.radius;
    }
    out.has_witness = true;
    out.witness_a = o.center + o.R * q;
    out.witness_b = c - s.radius * out.normal;
    return out;
  }
  // Cylinder.
  const Eigen::Vector3d d = c - o.center;
  const double z = d.dot(o.axis);
  Eigen::Vector3d radial = d - z * o.axis;
  const double rho = radial.norm();
  Eigen::Vector3d e;
  if (rho > 1e-12) {
    e = radial / rho;
  } else {
    Eigen::Vector3d t2;
    planeBasis(o.axis, Eigen::Vector3d::UnitX(), &e, &t2);
  }
  const double zc = std::clamp(z, -o.half_height, o.half_height);
  const double rc = std::min(rho, o.radius);
  const Eigen::Vector3d q = o.center + zc * o.axis + rc * e;
  if (rho > o.radius || std::abs(z) > o.half_height) {
    const Eigen::Vector3d diff = c - q;
    const double dist = diff.norm();
    out.normal = dist > 1e-12 ? Eigen::Vector3d(diff / dist) : e;
    out.distance = dist - s.radius;
  } else {
    const double side = o.radius - rho, cap = o.half_height - std::abs(z);
    if (side < cap) {
      out.normal = e;
      out.distance = -side - s.radius;
    } else {
      out.normal = sgn(z) * o.axis;
      out.distance = -cap - s.radius;
    }
  }
  out.has_witness = true;
  out.witness_a = q;
  out.witness_b = c - s.radius * out.normal;
  return out;
}

// Best of u and -u as a separating direction from a to b.
void consider(const ConvexBody& a, const ConvexBody& b, Eigen::Vector3d u, Separation* best) {
  const double n = u.norm();
  if (!(n > 1e-9)) return;
  u /= n;
  // separationAlong(a, b, ±u) = -b.support(∓u) - a.support(±u).
  double a_plus, a_minus, b_plus, b_minus;
  a.supportPair(u, &a_plus, &a_minus);
  b.supportPair(u, &b_plus, &b_minus);
  const double s_pos = -b_minus - a_plus;
  const double s_neg = -b_plus - a_minus;
  if (s_pos >= s_neg) {
    if (s_pos > best->distance) {
      best->distance = s_pos;
      best->normal = u;
    }
  } else if (s_neg > best->distance) {
    best->distance = s_neg;
    best->normal = -u;
  }
}

// Box-box separating axis test: exact for penetration (the minimum translation is along a face
// normal or an edge-edge cross product), a lower bound of the gap when apart. Stops at the
// first axis with a gap >= apart_at (that lower bound is the answer objectSeparation gives).
Separation boxBox(const ConvexBody& a, const ConvexBody& b, double apart_at) {
  Separation best;
  best.distance = -1e300;
  auto apart = [&] { return best.distance >= apart_at; };
  for (int i = 0; i < 3 && !apart(); ++i) consider(a, b, a.R.col(i), &best);
  for (int i = 0; i < 3 && !apart(); ++i) consider(a, b, b.R.col(i), &best);
  for (int i = 0; i < 3 && !apart(); ++i) {
    for (int j = 0; j < 3 && !apart(); ++j) {
      const Eigen::Vector3d c = a.R.col(i).cross(b.R.col(j));
      if (c.norm() > 1e-6) consider(a, b, c, &best);
    }
  }
  best.exact = best.distance <= 0.0;
  return best;
}

// FCL's GJK (independent solver, unsigned distance) between two separated shapes: the
// direction of its witness points. Never throws; returns false when FCL reports overlap or
// fails.
bool fclWitness(const ConvexBody& a, const ConvexBody& b, Eigen::Vector3d* p_a,
                Eigen::Vector3d* p_b) {
  auto transformOf = [](const ConvexBody& body) {
    fcl::Transform3d X = fcl::Transform3d::Identity();
    X.translation() = body.center;
    if (body.kind == Kind::kBox) {
      X.linear() = body.R;
    } else if (body.kind == Kind::kCylinder) {
      X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), body.axis)
                       .toRotationMatrix();
    }
    return X;
  };
  auto distanceWith = [&](const auto& ga, const auto& gb) {
    fcl::DistanceRequestd request(true, false, 0.0, 0.0, 1e-9, fcl::GST_INDEP);
    fcl::DistanceResultd result;
    const double d = fcl::distance(&ga, transformOf(a), &gb, transformOf(b), request, result);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    *p_a = result.nearest_points[0];
    *p_b = result.nearest_points[1];
    return p_a->allFinite() && p_b->allFinite();
  };
  try {
    auto withB = [&](const auto& ga) {
      if (b.kind == Kind::kBox) return distanceWith(ga, fcl::Boxd(2.0 * b.half));
      if (b.kind == Kind::kCylinder) {
        return distanceWith(ga, fcl::Cylinderd(b.radius, 2.0 * b.half_height));
      }
      return distanceWith(ga, fcl::Sphered(b.radius));
    };
    if (a.kind == Kind::kBox) return withB(fcl::Boxd(2.0 * a.half));
    if (a.kind == Kind::kCylinder) return withB(fcl::Cylinderd(a.radius, 2.0 * a.half_height));
    return withB(fcl::Sphered(a.radius));
  } catch (const std::exception&) {
    return false;
  }
}

// One level of the compass search below: 8 directions at angle `step` around the current
// one, the pattern turned by `phase`.
struct CompassLevel {
  double cs = 0.0, sn = 0.0, dir_c[8] = {}, dir_s[8] = {};
  CompassLevel() = default;
  CompassLevel(double step, double phase) {
    cs = std::cos(step);
    sn = std::sin(step);
    for (int k = 0; k < 8; ++k) {
      dir_c[k] = std::cos(phase + k * M_PI / 4.0);
      dir_s[k] = std::sin(phase + k * M_PI / 4.0);
    }
  }
};

constexpr double kFinestStep = 1e-6;
constexpr double kFirstStep = 0.05;

// The levels do not depend on the bodies: computed once, in the order the search visits them
// (the same arithmetic as computing them in place).
struct CompassLevels {
  CompassLevel finest{kFinestStep, 0.0};
  std::vector<CompassLevel> levels;  // levels[l]: the step after l reductions
  CompassLevels() {
    double step = kFirstStep, phase = 0.0;
    levels.emplace_back(step, phase);
    while (step > kFinestStep) {
      step *= 0.5;
      phase += 0.6180339887 * M_PI / 4.0;
      levels.emplace_back(step, phase);
    }
  }
};

const CompassLevels& compassLevels() {
  static const CompassLevels table;
  return table;
}

// Local search on the unit sphere for the maximum of the separation (a compass search whose
// pattern turns between step reductions). For separated convex bodies every local maximum is
// the global one.
Separation refineLocally(const ConvexBody& a, const ConvexBody& b, Separation start) {
  Eigen::Vector3d u = start.normal;
  double f = separationAlong(a, b, u);
  const CompassLevels& table = compassLevels();
  // One compass level: the first of 8 directions at angle `step` that improves f.
  const CompassLevel* level = &table.finest;
  auto tryLevel = [&]() {
    Eigen::Vector3d t1, t2;
    planeBasis(u, Eigen::Vector3d(0.3, 0.5, 0.8), &t1, &t2);
    const double cs = level->cs, sn = level->sn;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d v =
          (cs * u + sn * (level->dir_c[k] * t1 + level->dir_s[k] * t2)).normalized();
      const double fv = separationAlong(a, b, v);
      if (fv > f + 1e-13) {
        u = v;
        f = fv;
        return true;
      }
    }
    return false;
  };
  // A candidate that is already a local maximum (the usual face or witness direction) costs
  // one probe at the finest scale.
  if (!tryLevel()) return start;
  double step = kFirstStep;
  size_t l = 0;
  level = &table.levels[l];
  for (int iter = 0; iter < 400 && step > kFinestStep; ++iter) {
    if (!tryLevel()) {
      step *= 0.5;
      level = &table.levels[++l];
    }
  }
  if (f > start.distance) {
    start.normal = u;
    start.distance = f;
  }
  return start;
}

}  // namespace

Separation tableSeparation(const ConvexBody& table, const ConvexBody& b) {
  Separation s;
  s.normal = table.normal;
  s.distance = -b.support(-table.normal) + table.offset;
  s.exact = true;
  s.has_witness = true;
  s.witness_b = b.supportPoint(-table.normal);
  s.witness_a = s.witness_b - s.distance * table.normal;
  return s;
}

Separation objectSeparation(const ConvexBody& a, const ConvexBody& b, bool refine,
                            double apart_at) {
  if (b.kind == Kind::kSphere) return sphereAgainst(a, b);
  if (a.kind == Kind::kSphere) {
    Separation s = sphereAgainst(b, a);
    s.normal = -s.normal;
    std::swap(s.witness_a, s.witness_b);
    return s;
  }
  Separation best;
  if (a.kind == Kind::kBox && b.kind == Kind::kBox) {
    best = boxBox(a, b, apart_at);
    if (!refine || best.distance >= apart_at) return best;
  } else {
    // Box-cylinder or cylinder-cylinder: analytic candidate axes.
    best.distance = -1e300;
    struct Axes {
      Eigen::Vector3d u[3];
      int n = 0;
    } axes_a, axes_b;
    auto axesOf = [](const ConvexBody& body, Axes* axes) {
      if (body.kind == Kind::kBox) {
        for (int i = 0; i < 3; ++i) axes->u[axes->n++] = body.R.col(i);
      } else {
        axes->u[axes->n++] = body.axis;
      }
    };
    axesOf(a, &axes_a);
    axesOf(b, &axes_b);
    // The candidates in turn, until one shows a gap >= apart_at.
    auto tryAxis = [&](const Eigen::Vector3d& u) {
      if (best.distance < apart_at) consider(a, b, u, &best);
    };
    for (int i = 0; i < axes_a.n; ++i) tryAxis(axes_a.u[i]);
    for (int j = 0; j < axes_b.n; ++j) tryAxis(axes_b.u[j]);
    for (int i = 0; i < axes_a.n; ++i) {
      for (int j = 0; j < axes_b.n; ++j) tryAxis(axes_a.u[i].cross(axes_b.u[j]));
    }
    tryAxis(b.center - a.center);
    // Radial directions of each cylinder towards the other body's centre and box corners.
    auto radial = [&](const ConvexBody& cyl, const ConvexBody& other) {
      auto toward = [&](const Eigen::Vector3d& p) {
        const Eigen::Vector3d d = p - cyl.center;
        tryAxis(d - d.dot(cyl.axis) * cyl.axis);
      };
      toward(other.center);
      if (other.kind == Kind::kBox) {
        for (int i = 0; i < 8; ++i) {
          const Eigen::Vector3d l((i & 1) ? other.half.x() : -other.half.x(),
                                  (i & 2) ? other.half.y() : -other.half.y(),
                                  (i & 4) ? other.half.z() : -other.half.z());
          toward(other.center + other.R * l);
        }
      } else {
        for (double s : {-1.0, 1.0}) toward(other.center + s * other.half_height * other.axis);
      }
    };
    if (a.kind == Kind::kCylinder) radial(a, b);
    if (b.kind == Kind::kCylinder) radial(b, a);
  }
  if (best.distance >= apart_at) {
    best.exact = false;
    return best;
  }
  // FCL's GJK witness direction (only meaningful when apart).
  Eigen::Vector3d p_a, p_b;
  const bool witness = best.distance > 1e-6 && fclWitness(a, b, &p_a, &p_b);
  if (witness) consider(a, b, p_b - p_a, &best);
  best = refineLocally(a, b, best);
  if (witness) {
    best.has_witness = true;
    best.witness_a = p_a;
    best.witness_b = p_b;
  }
  best.exact = false;
  return best;
}

}  // namespace cairn::reasoning::detail
