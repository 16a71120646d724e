#include "convex_body.h"

#include <algorithm>
#include <cmath>

namespace cairn::reasoning::detail {
namespace {

double sgn(double x) { return x >= 0.0 ? 1.0 : -1.0; }

Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& n) {
  const Eigen::Vector3d other =
      std::abs(n.x()) < 0.6
          ? Eigen::Vector3d::UnitX()
          : (std::abs(n.y()) < 0.6 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ());
  return n.cross(other).normalized();
}

// Appends the vertices of the cap {x : u·x >= tau} of a convex polytope given by its vertices
// and edges: the vertices above tau and the edges' crossings of the plane u·x = tau.
void appendPolytopeCap(const Eigen::Vector3d* v, const double* s, int nv, const int (*edges)[2],
                       int ne, double tau, std::vector<Eigen::Vector3d>* out) {
  for (int i = 0; i < nv; ++i) {
    if (s[i] >= tau) out->push_back(v[i]);
  }
  for (int e = 0; e < ne; ++e) {
    const int i = edges[e][0], j = edges[e][1];
    const double fi = s[i] - tau, fj = s[j] - tau;
    if ((fi >= 0.0) != (fj >= 0.0)) out->push_back(v[i] + (fi / (fi - fj)) * (v[j] - v[i]));
  }
}

// cos and sin of 2 pi i / n for i < n, n in [8, 64] (the regular polygons of cylinder caps
// and rims): the same expressions as computed in place, evaluated once.
struct UnitCircleTable {
  static constexpr int kMin = 8, kMax = 64;
  double cos_phi[kMax + 1][kMax], sin_phi[kMax + 1][kMax];
  UnitCircleTable() {
    for (int n = kMin; n <= kMax; ++n) {
      for (int i = 0; i < n; ++i) {
        const double phi = 2.0 * M_PI * i / n;
        cos_phi[n][i] = std::cos(phi);
        sin_phi[n][i] = std::sin(phi);
      }
    }
  }
};

const UnitCircleTable& unitCircle() {
  static const UnitCircleTable table;
  return table;
}

}  // namespace

Eigen::Vector3d ConvexBody::supportPoint(const Eigen::Vector3d& u) const {
  switch (kind) {
    case Kind::kBox: {
      Eigen::Vector3d p = center;
      for (int k = 0; k < 3; ++k) p += sgn(R.col(k).dot(u)) * half[k] * R.col(k);
      return p;
    }
    case Kind::kCylinder: {
      const double ua = axis.dot(u);
      const Eigen::Vector3d perp = u - ua * axis;
      const double pn = perp.norm();
      Eigen::Vector3d p = center + sgn(ua) * half_height * axis;
      if (pn > 1e-12 * u.norm()) p += radius * perp / pn;
      return p;
    }
    case Kind::kSphere: {
      const double n = u.norm();
      return n > 0.0 ? Eigen::Vector3d(center + radius * u / n) : center;
    }
    case Kind::kTable:
      break;
  }
  return center;
}

double ConvexBody::boundingRadius() const {
  switch (kind) {
    case Kind::kBox:
      return half.norm();
    case Kind::kCylinder:
      return std::hypot(radius, half_height);
    case Kind::kSphere:
      return radius;
    case Kind::kTable:
      break;
  }
  return 1.0;
}

ConvexBody makeObjectBody(int id, const Primitive& primitive) {
  ConvexBody body;
  body.id = id;
  body.center = primitive.center();
  body.bounds = primitive.bounds();
  if (const Box* b = primitive.box()) {
    body.kind = ConvexBody::Kind::kBox;
    body.R = b->R_CB.normalized().toRotationMatrix();
    body.half = 0.5 * b->size;
  } else if (const Cylinder* c = primitive.cylinder()) {
    body.kind = ConvexBody::Kind::kCylinder;
    body.axis = c->axis.normalized();
    body.radius = c->radius;
    body.half_height = 0.5 * c->height;
  } else {
    body.kind = ConvexBody::Kind::kSphere;
    body.radius = primitive.sphere()->radius;
  }
  return body;
}

double boundingRadius(const Primitive& primitive) {
  // The same arithmetic as makeObjectBody followed by ConvexBody::boundingRadius.
  if (const Box* b = primitive.box()) return Eigen::Vector3d(0.5 * b->size).norm();
  if (const Cylinder* c = primitive.cylinder()) return std::hypot(c->radius, 0.5 * c->height);
  return primitive.sphere()->radius;
}

ConvexBody makeTableBody(int id, const Table& table) {
  ConvexBody body;
  body.kind = ConvexBody::Kind::kTable;
  body.id = id;
  body.normal = table.normal.normalized();
  body.offset = table.offset;
  return body;
}


void planeBasis(const Eigen::Vector3d& n, const Eigen::Vector3d& hint, Eigen::Vector3d* t1,
                Eigen::Vector3d* t2) {
  const double hn = hint.norm();
  Eigen::Vector3d t =
      hn > 0.0 ? Eigen::Vector3d(hint / hn - (hint.dot(n) / hn) * n) : Eigen::Vector3d::Zero();
  if (t.norm() < 0.05) t = anyPerpendicular(n);
  *t1 = t.normalized();
  *t2 = n.cross(*t1);
}

void appendFeature(const ConvexBody& body, const Eigen::Vector3d& u, double window,
                   const FeatureTolerance& tol, std::vector<Eigen::Vector3d>* out) {
  switch (body.kind) {
    case ConvexBody::Kind::kSphere:
      out->push_back(body.supportPoint(u));
      return;
    case ConvexBody::Kind::kBox: {
      static constexpr int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                            {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
      const Eigen::Vector3d nl = body.R.transpose() * u;
      double w = window;
      for (int k = 0; k < 3; ++k) {
        const double c = std::abs(nl[k]);
        if (c >= tol.cos_angle) {
          // The face with normal ±axis k, tilted by at most the feature angle: take it whole.
          double extent = 0.0;
          for (int j = 0; j < 3; ++j) {
            if (j != k) extent += 2.0 * body.half[j] * std::abs(nl[j]);
          }
          w = std::max(w, extent * (1.0 + 1e-9) + 1e-12);
        } else if (c <= tol.sin_angle) {
          // An edge along axis k nearly perpendicular to u: take it whole.
          w = std::max(w, 2.0 * body.half[k] * c * (1.0 + 1e-9) + 1e-12);
        }
      }
      Eigen::Vector3d v[8];
      double s[8];
      double h = -1e300;
      for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3d l((i & 1) ? body.half.x() : -body.half.x(),
                                (i & 2) ? body.half.y() : -body.half.y(),
                                (i & 4) ? body.half.z() : -body.half.z());
        v[i] = body.center + body.R * l;
        s[i] = u.dot(v[i]);
        h = std::max(h, s[i]);
      }
      appendPolytopeCap(v, s, 8, kEdges, 12, h - w, out);
      return;
    }
    case ConvexBody::Kind::kCylinder: {
      const Eigen::Vector3d& a = body.axis;
      const double ua = a.dot(u);
      const double r = body.radius, hh = body.half_height;
      const int k = std::max(8, tol.cylinder_segments);
      Eigen::Vector3d e1, e2;
      planeBasis(a, tol.hint, &e1, &e2);
      if (std::abs(ua) >= tol.cos_angle) {
        // The cap facing u, as a regular polygon.
        const Eigen::Vector3d cc = body.center + sgn(ua) * hh * a;
        if (k > UnitCircleTable::kMax) {
          for (int i = 0; i < k; ++i) {
            const double phi = 2.0 * M_PI * i / k;
            out->push_back(cc + r * (std::cos(phi) * e1 + std::sin(phi) * e2));
          }
          return;
        }
        const double* cos_phi = unitCircle().cos_phi[k];
        const double* sin_phi = unitCircle().sin_phi[k];
        out->reserve(out->size() + k);
        for (int i = 0; i < k; ++i) {
          out->push_back(cc + r * (cos_phi[i] * e1 + sin_phi[i] * e2));
        }
        return;
      }
      const Eigen::Vector3d perp = u - ua * a;
      const Eigen::Vector3d e = perp.normalized();
      if (std::abs(ua) <= tol.sin_angle) {
        // The side segment facing u, widened to the strip within `window` of it.
        const Eigen::Vector3d b = a.cross(e);
        const double ww = std::min(window, r);
        const double half_angle = std::acos(std::clamp(1.0 - ww / r, -1.0, 1.0));
        for (double sign_z : {-1.0, 1.0}) {
          const Eigen::Vector3d base = body.center + sign_z * hh * a;
          if (half_angle < 1e-6) {
            out->push_back(base + r * e);
          } else {
            out->push_back(base + r * (std::cos(half_angle) * e + std::sin(half_angle) * b));
            out->push_back(base + r * (std::cos(half_angle) * e - std::sin(half_angle) * b));
          }
        }
        return;
      }
      // A rim point: the support point plus the part of the polygonal prism within the window.
      out->push_back(body.supportPoint(u));
      constexpr int kMax = 64;
      const int kk = std::min(k * 2, kMax);
      Eigen::Vector3d v[2 * kMax];
      double s[2 * kMax];
      int edges[3 * kMax][2];
      static_assert(kMax == UnitCircleTable::kMax, "the table covers the rim polygons");
      const double* cos_phi = unitCircle().cos_phi[kk];
      const double* sin_phi = unitCircle().sin_phi[kk];
      for (int i = 0; i < kk; ++i) {
        const Eigen::Vector3d radial = r * (cos_phi[i] * e1 + sin_phi[i] * e2);
        v[i] = body.center - hh * a + radial;
        v[kk + i] = body.center + hh * a + radial;
        s[i] = u.dot(v[i]);
        s[kk + i] = u.dot(v[kk + i]);
        edges[i][0] = i;
        edges[i][1] = (i + 1) % kk;
        edges[kk + i][0] = kk + i;
        edges[kk + i][1] = kk + (i + 1) % kk;
        edges[2 * kk + i][0] = i;
        edges[2 * kk + i][1] = kk + i;
      }
      appendPolytopeCap(v, s, 2 * kk, edges, 3 * kk, body.support(u) - window, out);
      return;
    }
    case ConvexBody::Kind::kTable:
      return;
  }
}

}  // namespace cairn::reasoning::detail
