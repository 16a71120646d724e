#pragma once
// Internal: small convex-polygon routines in 2-D plane coordinates (metres), used by contact
// manifolds and support polygons. A "convex set" here is a convex polygon in counter-clockwise
// order, possibly degenerate: 1 vertex (a point), 2 vertices (a segment), >= 3 vertices (a
// polygon); empty means the empty set.

#include <Eigen/Core>
#include <vector>

namespace cairn::reasoning::detail {

using Point2 = Eigen::Vector2d;
using Polygon2 = std::vector<Point2, Eigen::aligned_allocator<Point2>>;

/// Convex hull, counter-clockwise, without collinear vertices. Sets thinner than `eps` collapse
/// to a segment (its two extreme points), sets smaller than `eps` to one point (the mean).
Polygon2 convexHull(Polygon2 points, double eps);

/// Reusable working buffers for the in-place routines below (one per caller; not shared between
/// threads). Their contents between calls mean nothing.
struct PolygonScratch {
  Polygon2 chain, clip_in, clip_out;
  std::vector<double> side;
};

/// The same hull written over *points (its storage reused; no allocation once the buffers have
/// grown).
void convexHullInPlace(Polygon2* points, double eps, PolygonScratch* scratch);

/// Intersection of two convex sets (any of point/segment/polygon), each boundary grown by `eps`
/// so that touching sets intersect, written into *out (its storage reused): again a convex set
/// (possibly empty). `out` must be neither `a` nor `b` nor one of the scratch's buffers.
void intersectConvex(const Polygon2& a, const Polygon2& b, double eps, PolygonScratch* scratch,
                     Polygon2* out);

/// Signed distance of p to the boundary of a convex set: positive inside a polygon, negative
/// outside; for a point or a segment (no interior) minus the distance to it. Empty: -infinity.
double signedDistanceInside(const Polygon2& poly, const Point2& p);

/// Area of a convex polygon (0 for points and segments).
double area(const Polygon2& poly);

}  // namespace cairn::reasoning::detail
