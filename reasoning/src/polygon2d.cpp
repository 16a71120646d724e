#include "polygon2d.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace cairn::reasoning::detail {
namespace {

double cross(const Point2& a, const Point2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Signed distance of x from the line of edge p->q (positive on the left = inside of a CCW
// polygon).
double edgeSide(const Point2& p, const Point2& q, const Point2& x) {
  const Point2 e = q - p;
  const double len = e.norm();
  if (len < 1e-15) return (x - p).norm() < 1e-15 ? 0.0 : -(x - p).norm();
  return cross(e, x - p) / len;
}

// Closest points of segments [p0,p1] and [q0,q1] (Ericson, Real-Time Collision Detection 5.1.9).
void closestSegmentSegment(const Point2& p0, const Point2& p1, const Point2& q0, const Point2& q1,
                           Point2* cp, Point2* cq) {
  const Point2 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  constexpr double kTiny = 1e-30;
  if (a <= kTiny && e <= kTiny) {
    s = t = 0.0;
  } else if (a <= kTiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > kTiny ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  *cp = p0 + s * d1;
  *cq = q0 + t * d2;
}

// Sets *out to one point or to the segment [p, q].
void setPoint(const Point2& p, Polygon2* out) {
  out->resize(1);
  (*out)[0] = p;
}
void setSegment(const Point2& p, const Point2& q, Polygon2* out) {
  out->resize(2);
  (*out)[0] = p;
  (*out)[1] = q;
}

// A point or segment clipped by a convex polygon (>= 3 vertices) grown by eps, into *out (not
// an input).
void clipSmallByPolygon(const Polygon2& small, const Polygon2& poly, double eps, Polygon2* out) {
  out->clear();
  const size_t n = poly.size();
  if (small.size() == 1) {
    for (size_t i = 0; i < n; ++i) {
      if (edgeSide(poly[i], poly[(i + 1) % n], small[0]) < -eps) return;
    }
    out->assign(small.begin(), small.end());
    return;
  }
  const Point2& s0 = small[0];
  const Point2& s1 = small[1];
  double t_lo = 0.0, t_hi = 1.0;
  for (size_t i = 0; i < n; ++i) {
    const double f0 = edgeSide(poly[i], poly[(i + 1) % n], s0) + eps;
    const double f1 = edgeSide(poly[i], poly[(i + 1) % n], s1) + eps;
    if (f0 < 0.0 && f1 < 0.0) return;
    if (f0 >= 0.0 && f1 >= 0.0) continue;
    const double t = f0 / (f0 - f1);
    if (f0 < 0.0) {
      t_lo = std::max(t_lo, t);
    } else {
      t_hi = std::min(t_hi, t);
    }
    if (t_lo > t_hi) return;
  }
  const Point2 a = s0 + t_lo * (s1 - s0);
  const Point2 b = s0 + t_hi * (s1 - s0);
  if ((b - a).norm() <= 1e-12) {
    setPoint(a, out);
    return;
  }
  setSegment(a, b, out);
}

// Both inputs are points or segments; the result into *out (not an input).
void intersectSmall(const Polygon2& a, const Polygon2& b, double eps, Polygon2* out) {
  out->clear();
  const Point2 a0 = a[0], a1 = a.size() > 1 ? a[1] : a[0];
  const Point2 b0 = b[0], b1 = b.size() > 1 ? b[1] : b[0];
  const Point2 da = a1 - a0, db = b1 - b0;
  const double la = da.norm(), lb = db.norm();
  // Two segments that are nearly parallel and collinear overlap in an interval.
  if (la > eps && lb > eps && std::abs(cross(da, db)) <= 1e-6 * la * lb) {
    const Point2 ua = da / la;
    const double off0 = std::abs(cross(ua, b0 - a0));
    const double off1 = std::abs(cross(ua, b1 - a0));
    if (std::max(off0, off1) > eps) return;
    const double t0 = ua.dot(b0 - a0), t1 = ua.dot(b1 - a0);
    const double lo = std::max(0.0, std::min(t0, t1) - eps);
    const double hi = std::min(la, std::max(t0, t1) + eps);
    if (lo > hi) return;
    const Point2 p = a0 + lo * ua, q = a0 + hi * ua;
    if ((q - p).norm() <= 1e-12) {
      setPoint(p, out);
      return;
    }
    setSegment(p, q, out);
    return;
  }
  Point2 cp, cq;
  closestSegmentSegment(a0, a1, b0, b1, &cp, &cq);
  if ((cp - cq).norm() > eps) return;
  setPoint(Point2(0.5 * (cp + cq)), out);
}

}  // namespace

Polygon2 convexHull(Polygon2 points, double eps) {
  PolygonScratch scratch;
  convexHullInPlace(&points, eps, &scratch);
  return points;
}

void convexHullInPlace(Polygon2* points_io, double eps, PolygonScratch* scratch) {
  Polygon2& points = *points_io;
  if (points.empty()) return;
  Point2 mean = Point2::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  std::sort(points.begin(), points.end(), [](const Point2& p, const Point2& q) {
    return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y());
  });
  // Coincident: closer than 1e-14. The square root only where the squared distance is not
  // clearly above 1e-28 (sqrt is correctly rounded: a square 1e-7 above it has a root > 1e-14).
  points.erase(std::unique(points.begin(), points.end(),
                           [](const Point2& p, const Point2& q) {
                             const double sq = (p - q).squaredNorm();
                             return sq < 1.0000001e-28 && std::sqrt(sq) < 1e-14;
                           }),
               points.end());
  // `hull` is *points_io from here on; the chain is built in the scratch.
  Polygon2& hull = points;
  if (points.size() > 2) {
    // Andrew's monotone chain; drops collinear points.
    Polygon2& chain = scratch->chain;
    chain.resize(2 * points.size());
    size_t k = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      while (k >= 2 && cross(chain[k - 1] - chain[k - 2], points[i] - chain[k - 2]) <= 0.0) --k;
      chain[k++] = points[i];
    }
    for (size_t i = points.size() - 1, t = k + 1; i-- > 0;) {
      while (k >= t && cross(chain[k - 1] - chain[k - 2], points[i] - chain[k - 2]) <= 0.0) --k;
      chain[k++] = points[i];
    }
    // The chain becomes *points_io (the storages exchanged, so nothing copied).
    hull.swap(chain);
    hull.resize(k > 1 ? k - 1 : k);
  }
  // A polygon whose area is large for its perimeter is neither thin nor small, which the
  // diameter search below (quadratic in the vertices) would only confirm: every vertex lies
  // within `width` of the diameter's line and any two within half the perimeter P of each other,
  // so area <= width * P; with twice the area >= 4 eps P1 (P1 >= P the L1 perimeter)
  // width >= 2 eps and the diameter >= width, by a margin far above the rounding error.
  bool fat = false;
  if (hull.size() >= 3) {
    double area2 = 0.0, perimeter1 = 0.0;
    for (size_t i = 0; i < hull.size(); ++i) {
      const Point2& p = hull[i];
      const Point2& q = hull[i + 1 < hull.size() ? i + 1 : 0];
      area2 += cross(p - hull[0], q - hull[0]);
      perimeter1 += std::abs(q.x() - p.x()) + std::abs(q.y() - p.y());
    }
    fat = std::isfinite(area2) && std::isfinite(perimeter1) && area2 >= 4.0 * eps * perimeter1 &&
          area2 > 0.0;
  }
  // Collapse degenerate sets: a diameter shorter than eps is a point; a width below eps is a
  // segment between the diameter's end points.
  // The norm (a square root) only where the squared distance exceeds the square of the best so
  // far: sqrt is monotone, so a pair at or below it cannot beat the best (the same pair wins).
  size_t pi = 0, qi = 0;
  double diameter = 0.0, diameter_sq = 0.0;
  for (size_t i = 0; i < hull.size() && !fat; ++i) {
    for (size_t j = i + 1; j < hull.size(); ++j) {
      const double sq = (hull[i] - hull[j]).squaredNorm();
      if (!(sq > diameter_sq)) continue;
      const double d = std::sqrt(sq);
      if (d > diameter) {
        diameter = d;
        diameter_sq = sq;
        pi = i;
        qi = j;
      }
    }
  }
  if (!fat) {
    if (diameter < eps) {
      setPoint(mean, &hull);
      return;
    }
    if (hull.size() <= 2) return;
    const Point2 u = (hull[qi] - hull[pi]) / diameter;
    double width = 0.0;
    for (const auto& p : hull) width = std::max(width, std::abs(cross(u, p - hull[pi])));
    if (width < eps) {
      const Point2 p = hull[pi], q = hull[qi];
      setSegment(p, q, &hull);
      return;
    }
  }
  // Drop vertices within eps of the segment joining their neighbours.
  for (bool changed = true; changed && hull.size() > 3;) {
    changed = false;
    for (size_t i = 0; i < hull.size() && hull.size() > 3; ++i) {
      const Point2& p = hull[(i + hull.size() - 1) % hull.size()];
      const Point2& q = hull[(i + 1) % hull.size()];
      // -cross / len < eps, len = |q - p|: skipped without the square root where -cross
      // exceeds eps times the L1 length (>= len) by more than the rounding can make up.
      const Point2 d = q - p;
      const double c = -cross(d, hull[i] - p);
      if (c > eps * (std::abs(d.x()) + std::abs(d.y())) * (1.0 + 1e-12)) continue;
      const double len = d.norm();
      if (len > 0.0 && c / len < eps) {
        hull.erase(hull.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
      }
    }
  }
}

void intersectConvex(const Polygon2& a, const Polygon2& b, double eps, PolygonScratch* scratch,
                     Polygon2* result) {
  result->clear();
  if (a.empty() || b.empty()) return;
  // Exact where the sets overlap; the tolerance only makes touching sets meet.
  constexpr double kExact = 1e-9;
  if (eps > kExact) {
    intersectConvex(a, b, kExact, scratch, result);
    if (!result->empty()) return;
  }
  if (a.size() >= 3 && b.size() >= 3) {
    // Sutherland-Hodgman: clip a by every edge of b (grown by eps). Two buffers alternate (the
    // scratch's; the nested exact call above has finished with them).
    Polygon2& out = scratch->clip_out;
    Polygon2& in = scratch->clip_in;
    out.assign(a.begin(), a.end());
    std::vector<double>& side = scratch->side;  // edgeSide of each input vertex, + eps
    for (size_t i = 0; i < b.size() && !out.empty(); ++i) {
      const Point2& p = b[i];
      const Point2& q = b[(i + 1) % b.size()];
      in.swap(out);
      out.clear();
      // Each vertex's side once (the same arithmetic as edgeSide, the edge's length hoisted).
      const Point2 edge = q - p;
      const double len = edge.norm();
      if (len >= 1e-15 && eps >= 0.0) {
        // Every vertex on the inner side (cross >= 0, so side >= eps >= 0): the clip keeps the
        // polygon as it is.
        bool inside = true;
        for (size_t k = 0; k < in.size() && inside; ++k) inside = cross(edge, in[k] - p) >= 0.0;
        if (inside) {
          in.swap(out);
          continue;
        }
      }
      side.resize(in.size());
      for (size_t k = 0; k < in.size(); ++k) {
        side[k] = (len < 1e-15 ? edgeSide(p, q, in[k]) : cross(edge, in[k] - p) / len) + eps;
      }
      for (size_t k = 0; k < in.size(); ++k) {
        const size_t next = k + 1 < in.size() ? k + 1 : 0;
        const Point2& s = in[k];
        const Point2& e = in[next];
        const double fs = side[k];
        const double fe = side[next];
        if (fs >= 0.0) out.push_back(s);
        if ((fs >= 0.0) != (fe >= 0.0)) out.push_back(s + (fs / (fs - fe)) * (e - s));
      }
    }
    result->swap(out);  // the storages exchanged, nothing copied
    convexHullInPlace(result, 1e-9, scratch);
    return;
  }
  if (a.size() >= 3) {
    clipSmallByPolygon(b, a, eps, result);
  } else if (b.size() >= 3) {
    clipSmallByPolygon(a, b, eps, result);
  } else {
    intersectSmall(a, b, eps, result);
  }
}

double signedDistanceInside(const Polygon2& poly, const Point2& p) {
  if (poly.empty()) return -std::numeric_limits<double>::infinity();
  if (poly.size() == 1) return -(p - poly[0]).norm();
  if (poly.size() == 2) {
    Point2 cp, cq;
    closestSegmentSegment(poly[0], poly[1], p, p, &cp, &cq);
    return -(cp - p).norm();
  }
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < poly.size(); ++i) {
    d = std::min(d, edgeSide(poly[i], poly[(i + 1) % poly.size()], p));
  }
  return d;
}

double area(const Polygon2& poly) {
  if (poly.size() < 3) return 0.0;
  double a = 0.0;
  for (size_t i = 0; i < poly.size(); ++i) a += cross(poly[i], poly[(i + 1) % poly.size()]);
  return 0.5 * a;
}

}  // namespace cairn::reasoning::detail
