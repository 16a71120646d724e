#include "cairn/reasoning/contact_detector.h"

#include <algorithm>
#include <cmath>

#include "cairn/core/error.h"
#include "cairn/core/validation.h"
#include "convex_body.h"
#include "narrow_phase.h"
#include "polygon2d.h"

namespace cairn::reasoning {
namespace {

using detail::ConvexBody;
using detail::Point2;
using detail::Polygon2;

// Projection of 3-D points onto the plane basis (t1, t2), convex hull, into *out (its storage
// reused).
void project(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& t1,
             const Eigen::Vector3d& t2, detail::PolygonScratch* scratch, Polygon2* out) {
  out->clear();
  for (const auto& x : points) out->emplace_back(t1.dot(x), t2.dot(x));
  detail::convexHullInPlace(out, 1e-6, scratch);
}

// Removes vertices of a convex polygon, each time the one whose triangle with its neighbours is
// smallest (the first of equal ones), until at most max_points remain. A removal changes the
// triangles of its two neighbours only, so only theirs are recomputed (*area: the buffer).
void decimate(Polygon2* poly, int max_points, std::vector<double>* area_io) {
  if (!(static_cast<int>(poly->size()) > max_points && poly->size() > 3)) return;
  std::vector<double>& area = *area_io;
  auto triangle = [poly](size_t i) {
    const size_t n = poly->size();
    const Point2& a = (*poly)[(i + n - 1) % n];
    const Point2& b = (*poly)[i];
    const Point2& c = (*poly)[(i + 1) % n];
    const Point2 u = b - a, v = c - a;
    return std::abs(u.x() * v.y() - u.y() * v.x());
  };
  area.resize(poly->size());
  for (size_t i = 0; i < poly->size(); ++i) area[i] = triangle(i);
  while (static_cast<int>(poly->size()) > max_points && poly->size() > 3) {
    const size_t n = poly->size();
    size_t best = 0;
    double best_area = 1e300;
    for (size_t i = 0; i < n; ++i) {
      if (area[i] < best_area) {
        best_area = area[i];
        best = i;
      }
    }
    poly->erase(poly->begin() + static_cast<std::ptrdiff_t>(best));
    area.erase(area.begin() + static_cast<std::ptrdiff_t>(best));
    const size_t m = n - 1;
    const size_t before = (best + m - 1) % m, after = best % m;
    area[before] = triangle(before);
    area[after] = triangle(after);
  }
}

std::vector<Eigen::Vector3d> lift(const Polygon2& region, const Eigen::Vector3d& t1,
                                  const Eigen::Vector3d& t2, const Eigen::Vector3d& n,
                                  double level) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(region.size());
  for (const auto& q : region) out.push_back(q.x() * t1 + q.y() * t2 + level * n);
  return out;
}

// By (body_a, body_b), the order findContacts returns (one contact per pair).
void sortContacts(std::vector<Contact>* contacts) {
  std::sort(contacts->begin(), contacts->end(), [](const Contact& x, const Contact& y) {
    return x.body_a < y.body_a || (x.body_a == y.body_a && x.body_b < y.body_b);
  });
}

class Detector {
 public:
  Detector(const Scene& scene, const ContactOptions& options) : scene_(scene), options_(options) {
    hint_ = scene.gravity.norm() > 0.0 ? scene.gravity : Eigen::Vector3d(-scene.table.normal);
    tol_.cos_angle = std::cos(options.feature_angle);
    tol_.sin_angle = std::sin(options.feature_angle);
    tol_.cylinder_segments = options.cylinder_segments;
    tol_.hint = hint_;
    table_ = detail::makeTableBody(kTableId, scene.table);
    detail::planeBasis(table_.normal, hint_, &table_t1_, &table_t2_);
    if (scene.table.hull.size() >= 3) {
      Polygon2 hull;
      for (const auto& v : scene.table.hull) hull.emplace_back(table_t1_.dot(v), table_t2_.dot(v));
      hull = detail::convexHull(std::move(hull), 1e-9);
      // Grow by the margin: every edge moves out by m (mitred vertices).
      const double m = options.table_hull_margin;
      const size_t k = hull.size();
      if (k >= 3 && m > 0.0) {
        std::vector<Point2, Eigen::aligned_allocator<Point2>> normal(k);
        for (size_t i = 0; i < k; ++i) {
          const Point2 e = (hull[(i + 1) % k] - hull[i]).normalized();
          normal[i] = Point2(e.y(), -e.x());  // outward for counter-clockwise order
        }
        for (size_t i = 0; i < k; ++i) {
          const Point2& n0 = normal[(i + k - 1) % k];
          const Point2& n1 = normal[i];
          table_hull_.push_back(hull[i] + m * (n0 + n1) / std::max(1.0 + n0.dot(n1), 1e-3));
        }
      } else if (k >= 3) {
        table_hull_ = hull;
      }
    }
    bodies_.reserve(scene.objects.size());
    for (const auto& o : scene.objects)
      bodies_.push_back(detail::makeObjectBody(o.id, o.primitive));
  }

  // All contacts; with `changed` (one flag per object), only those of the pairs (and table
  // contacts) with a changed object, unsorted.
  std::vector<Contact> run(const std::vector<char>* changed = nullptr) {
    std::vector<Contact> contacts;
    auto isChanged = [changed](size_t i) { return changed == nullptr || (*changed)[i] != 0; };
    for (size_t i = 0; i < bodies_.size(); ++i) {
      if (!isChanged(i)) continue;
      Contact c;
      if (tableContact(bodies_[i], &c)) contacts.push_back(std::move(c));
    }
    const double d = options_.delta;
    for (size_t i = 0; i < bodies_.size(); ++i) {
      const Eigen::AlignedBox3d grown(bodies_[i].bounds.min().array() - d,
                                      bodies_[i].bounds.max().array() + d);
      for (size_t j = i + 1; j < bodies_.size(); ++j) {
        if (!isChanged(i) && !isChanged(j)) continue;
        if (!grown.intersects(bodies_[j].bounds)) continue;
        const bool ordered = bodies_[i].id < bodies_[j].id;
        const ConvexBody& a = ordered ? bodies_[i] : bodies_[j];
        const ConvexBody& b = ordered ? bodies_[j] : bodies_[i];
        Contact c;
        if (objectContact(a, b, &c)) contacts.push_back(std::move(c));
      }
    }
    if (changed == nullptr) sortContacts(&contacts);
    return contacts;
  }

 private:
  bool tableContact(const ConvexBody& b, Contact* out) const {
    const detail::Separation s = detail::tableSeparation(table_, b);
    if (!(s.distance < options_.delta)) return false;
    const Eigen::Vector3d& n = table_.normal;
    std::vector<Eigen::Vector3d>& feature = poly_.fa;
    feature.clear();
    detail::appendFeature(b, -n, options_.feature_depth + std::max(0.0, -s.distance), tol_,
                          &feature);
    // The detector's polygons: one body after another, no allocation once grown.
    Polygon2& region = poly_.region;
    project(feature, table_t1_, table_t2_, &poly_.scratch, &region);
    if (!table_hull_.empty()) {
      detail::intersectConvex(region, table_hull_, options_.overlap_tolerance, &poly_.scratch,
                              &poly_.clipped);
      region.swap(poly_.clipped);
      if (region.empty()) return false;  // beyond the table's edge
    }
    out->body_a = kTableId;
    out->body_b = b.id;
    out->normal = n;
    out->distance = s.distance;
    decimate(&region, options_.max_points, &poly_.area);
    out->points = lift(region, table_t1_, table_t2_, n, -table_.offset + 0.5 * s.distance);
    return true;
  }

  // Contact region along the separation's normal into *out; empty when the features do not
  // face each other.
  void region(const ConvexBody& a, const ConvexBody& b, const detail::Separation& s,
              Eigen::Vector3d* t1, Eigen::Vector3d* t2, Polygon2* out) const {
    const Eigen::Vector3d& n = s.normal;
    const double window = options_.feature_depth + std::max(0.0, -s.distance);
    // The detector's buffers: one pair after another, thousands per analysed scene.
    std::vector<Eigen::Vector3d>& fa = poly_.fa;
    std::vector<Eigen::Vector3d>& fb = poly_.fb;
    fa.clear();
    fb.clear();
    detail::appendFeature(a, n, window, tol_, &fa);
    detail::appendFeature(b, -n, window, tol_, &fb);
    detail::planeBasis(n, hint_, t1, t2);
    project(fa, *t1, *t2, &poly_.scratch, &poly_.a);
    project(fb, *t1, *t2, &poly_.scratch, &poly_.b);
    detail::intersectConvex(poly_.a, poly_.b, options_.overlap_tolerance, &poly_.scratch, out);
  }

  bool objectContact(const ConvexBody& a, const ConvexBody& b, Contact* out) const {
    // Pairs found apart by delta or more need no exact separation.
    const double d = options_.delta;
    detail::Separation s = detail::objectSeparation(a, b, /*refine=*/false, /*apart_at=*/d);
    if (!(s.distance < options_.delta)) return false;
    Eigen::Vector3d t1, t2;
    Polygon2& r = poly_.region;
    region(a, b, s, &t1, &t2, &r);
    if (r.empty() && a.kind == ConvexBody::Kind::kBox && b.kind == ConvexBody::Kind::kBox) {
      // The analytic axis is not where the bodies face each other (box-box apart at a corner):
      // search for the true separating direction.
      s = detail::objectSeparation(a, b, /*refine=*/true, /*apart_at=*/d);
      if (!(s.distance < options_.delta)) return false;
      region(a, b, s, &t1, &t2, &r);
    }
    const Eigen::Vector3d& n = s.normal;
    const double level = 0.5 * (a.support(n) - b.support(-n));
    out->body_a = a.id;
    out->body_b = b.id;
    out->normal = n;
    out->distance = s.distance;
    if (!r.empty()) {
      decimate(&r, options_.max_points, &poly_.area);
      out->points = lift(r, t1, t2, n, level);
    } else {
      // Fall back to one point: the witness points' midpoint, or the support points' midpoint.
      const Eigen::Vector3d p =
          s.has_witness ? Eigen::Vector3d(0.5 * (s.witness_a + s.witness_b))
                        : Eigen::Vector3d(0.5 * (a.supportPoint(n) + b.supportPoint(-n)));
      out->points = {p - (n.dot(p) - level) * n};
    }
    return true;
  }

  // Working features and polygons of the queries above: this thread's, so that their storage
  // outlives the detector (one per sampled scene) and is not grown again for every scene.
  struct Polygons {
    std::vector<Eigen::Vector3d> fa, fb;
    std::vector<double> area;  // decimate()'s
    detail::PolygonScratch scratch;
    Polygon2 a, b, region, clipped;
  };
  [[gnu::noinline]] static Polygons& threadPolygons() {
    thread_local Polygons polygons;
    return polygons;
  }
  Polygons& poly_ = threadPolygons();

  const Scene& scene_;
  const ContactOptions& options_;
  Eigen::Vector3d hint_;
  detail::FeatureTolerance tol_;
  ConvexBody table_;
  Eigen::Vector3d table_t1_, table_t2_;
  Polygon2 table_hull_;  // empty: unbounded
  std::vector<ConvexBody> bodies_;
};

}  // namespace

bool ContactOptions::isValid(std::string* why) const {
  if (!(std::isfinite(delta) && delta > 0.0)) return fail(why, "contact delta must be > 0");
  if (!(feature_angle >= 0.0 && feature_angle <= M_PI / 4)) {
    return fail(why, "contact feature_angle must be in [0, pi/4]");
  }
  if (!(std::isfinite(feature_depth) && feature_depth >= 0.0)) {
    return fail(why, "contact feature_depth must be >= 0");
  }
  if (!(std::isfinite(overlap_tolerance) && overlap_tolerance >= 0.0)) {
    return fail(why, "contact overlap_tolerance must be >= 0");
  }
  if (!(std::isfinite(table_hull_margin) && table_hull_margin >= 0.0)) {
    return fail(why, "contact table_hull_margin must be >= 0");
  }
  if (cylinder_segments < 8 || cylinder_segments > 64) {
    return fail(why, "contact cylinder_segments must be in [8, 64]");
  }
  if (max_points < 3) return fail(why, "contact max_points must be >= 3");
  return true;
}

void validateScene(const Scene& scene) {
  const std::string table_problem = scene.table.problem();
  if (!table_problem.empty()) throw InputError("scene table: " + table_problem);
  if (!scene.gravity.allFinite()) throw InputError("scene gravity is not finite");
  // Runs once per sampled scene (twice per analysis): the messages are built only on failure.
  auto name = [](int id) { return "scene object " + std::to_string(id); };
  std::vector<int> ids;
  ids.reserve(scene.objects.size());
  for (const auto& o : scene.objects) {
    if (o.id < 2) throw InputError(name(o.id) + ": object ids must be >= 2 (1 is the table)");
    if (std::find(ids.begin(), ids.end(), o.id) != ids.end()) {
      throw InputError(name(o.id) + ": id appears twice");
    }
    ids.push_back(o.id);
    const std::string why = o.primitive.problem();
    if (!why.empty()) throw InputError(name(o.id) + ": " + why);
  }
}

std::vector<Contact> findContacts(const Scene& scene, const ContactOptions& options) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("contact options: " + why);
  validateScene(scene);
  return Detector(scene, options).run();
}

std::vector<Contact> updateContacts(const Scene& scene, const std::vector<Contact>& previous,
                                    const std::vector<int>& changed,
                                    const ContactOptions& options) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("contact options: " + why);
  validateScene(scene);
  std::vector<char> flags(scene.objects.size(), 0);
  for (int id : changed) {
    const int k = scene.indexOf(id);
    if (k >= 0) flags[static_cast<size_t>(k)] = 1;
  }
  std::vector<Contact> contacts = Detector(scene, options).run(&flags);
  const auto unchanged = [&](int id) {
    if (id == kTableId) return true;
    const int k = scene.indexOf(id);
    return k >= 0 && !flags[static_cast<size_t>(k)];
  };
  // Kept: the contacts of two unchanged bodies of the scene.
  for (const Contact& c : previous) {
    if (unchanged(c.body_a) && unchanged(c.body_b)) contacts.push_back(c);
  }
  sortContacts(&contacts);
  return contacts;
}

}  // namespace cairn::reasoning
