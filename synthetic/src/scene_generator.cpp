#include "cairn/synthetic/scene_generator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "cairn/core/error.h"
#include "cairn/core/validation.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/renderer.h"

namespace cairn::synthetic {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool finiteNonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

double uniform(Rng& rng, double lo, double hi) {
  if (!(hi > lo)) return lo;
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// Log-uniform in [lo, hi] (sizes: small and large objects equally likely per factor).
double logUniform(Rng& rng, double lo, double hi) {
  if (!(hi > lo)) return lo;
  return std::exp(uniform(rng, std::log(lo), std::log(hi)));
}

bool chance(Rng& rng, double p) { return uniform(rng, 0.0, 1.0) < p; }

/// An oriented bounding box: centre, rotation (columns: box axes), half extents.
struct Obb {
  Eigen::Vector3d c;
  Eigen::Matrix3d R;
  Eigen::Vector3d h;
};

Obb obbOf(const Primitive& primitive) {
  if (const Box* box = primitive.box()) {
    return {box->center, box->R_CB.normalized().toRotationMatrix(), 0.5 * box->size};
  }
  if (const Cylinder* cylinder = primitive.cylinder()) {
    const Eigen::Matrix3d R =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), cylinder->axis.normalized())
            .toRotationMatrix();
    return {cylinder->center, R,
            Eigen::Vector3d(cylinder->radius, cylinder->radius, 0.5 * cylinder->height)};
  }
  const Sphere& sphere = *primitive.sphere();
  return {sphere.center, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(sphere.radius)};
}

/// Whether two OBBs interpenetrate by more than `tolerance` along every separating axis (the
/// 15 axes of the separating-axis theorem); touching boxes do not overlap.
bool overlaps(const Obb& a, const Obb& b, double tolerance) {
  const Eigen::Vector3d t = b.c - a.c;
  std::vector<Eigen::Vector3d> axes;
  for (int i = 0; i < 3; ++i) axes.push_back(a.R.col(i));
  for (int i = 0; i < 3; ++i) axes.push_back(b.R.col(i));
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d axis = a.R.col(i).cross(b.R.col(j));
      if (axis.norm() > 1e-6) axes.push_back(axis.normalized());
    }
  }
  for (const Eigen::Vector3d& axis : axes) {
    double ra = 0.0, rb = 0.0;
    for (int i = 0; i < 3; ++i) {
      ra += a.h[i] * std::abs(a.R.col(i).dot(axis));
      rb += b.h[i] * std::abs(b.R.col(i).dot(axis));
    }
    if (std::abs(t.dot(axis)) >= ra + rb - tolerance) return false;
  }
  return true;
}

Eigen::Quaterniond yawRotation(double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

Box makeBox(const Eigen::Vector3d& size, const Eigen::Vector3d& center,
            const Eigen::Quaterniond& rotation) {
  Box box;
  box.size = size;
  box.center = center;
  box.R_CB = rotation.normalized();
  return box;
}

Cylinder makeUprightCylinder(double radius, double height, const Eigen::Vector3d& center) {
  Cylinder cylinder;
  cylinder.radius = radius;
  cylinder.height = height;
  cylinder.center = center;
  cylinder.axis = Eigen::Vector3d::UnitZ();
  return cylinder;
}

/// A structure in its own frame S (z up, origin on the table) before placement, with the indices
/// (into the draft's objects) it rests on or leans against, exempt from the overlap test.
struct Structure {
  std::string kind;
  std::vector<Primitive> parts_S;
  std::vector<int> exempt_ids;  ///< existing objects the parts may touch
  bool fixed_pose = false;      ///< already in the world frame (built on an existing object)
};

/// The scene being drawn.
class Draft {
 public:
  Draft(const SceneGeneratorOptions& options, int object_count, Rng& rng)
      : options_(options), rng_(rng) {
    // The objects' region grows with their number; the table leaves a margin around it.
    hx_ = std::min(0.12 + 0.02 * object_count, 0.32);
    hy_ = 0.75 * hx_;
    const double tx = hx_ + 0.25, ty = hy_ + 0.25;
    scene_.table.normal = Eigen::Vector3d::UnitZ();
    scene_.table.offset = 0.0;
    scene_.table.hull = {Eigen::Vector3d(-tx, -ty, 0), Eigen::Vector3d(tx, -ty, 0),
                         Eigen::Vector3d(tx, ty, 0), Eigen::Vector3d(-tx, ty, 0)};
    scene_.gravity = defaultGravity();
  }

  const Scene& scene() const { return scene_; }
  int count() const { return static_cast<int>(scene_.objects.size()); }

  /// An extent drawn log-uniformly in [lo, hi] intersected with the options' size range.
  double extent(double lo, double hi) {
    lo = std::max(lo, options_.min_size);
    hi = std::min(hi, options_.max_size);
    if (hi < lo) return std::clamp(0.5 * (lo + hi), options_.min_size, options_.max_size);
    return logUniform(rng_, lo, hi);
  }

  /// One object standing on the table at the origin of S.
  Structure single() {
    Structure s{"single", {}, {}, false};
    const double type = uniform(rng_, 0.0, 1.0);
    if (type < 0.5) {
      const double a = extent(0.03, 0.25), b = extent(0.03, 0.25);
      const double c = extent(0.02, std::min(0.30, 3.0 * std::min(a, b)));
      s.parts_S.push_back(makeBox({a, b, c}, {0, 0, 0.5 * c}, Eigen::Quaterniond::Identity()));
    } else if (type < 0.8) {
      if (chance(rng_, 0.7)) {
        const double r = 0.5 * extent(0.03, 0.12);
        const double h = extent(0.03, std::min(0.30, 10.0 * r));
        s.parts_S.push_back(makeUprightCylinder(r, h, {0, 0, 0.5 * h}));
      } else {
        const double r = 0.5 * extent(0.03, 0.10);
        const double h = extent(std::max(0.05, 2.0 * r), 0.30);
        Cylinder lying = makeUprightCylinder(r, h, {0, 0, r});
        lying.axis = Eigen::Vector3d::UnitX();
        s.parts_S.push_back(lying);
      }
    } else {
      Sphere sphere;
      sphere.radius = 0.5 * extent(0.03, 0.16);
      sphere.center = {0, 0, sphere.radius};
      s.parts_S.push_back(sphere);
    }
    return s;
  }

  /// An object on the flat top of an existing box (local z up) or upright cylinder.
  bool stacked(Structure* out) {
    std::vector<int> candidates;
    for (int i = 0; i < count(); ++i) {
      const Primitive& p = scene_.objects[static_cast<std::size_t>(i)].primitive;
      if (flatTop(p)) candidates.push_back(i);
    }
    if (candidates.empty()) return false;
    const int index = candidates[static_cast<std::size_t>(
        std::uniform_int_distribution<int>(0, static_cast<int>(candidates.size()) - 1)(rng_))];
    const SceneObject& support = scene_.objects[static_cast<std::size_t>(index)];
    const Primitive& p = support.primitive;
    const double top = p.bounds().max().z();
    // The support's top: a rectangle (half extents, frame) or a disc.
    Eigen::Vector2d half;
    Eigen::Quaterniond R = Eigen::Quaterniond::Identity();
    bool disc = false;
    if (const Box* box = p.box()) {
      half = 0.5 * box->size.head<2>();
      R = box->R_CB;
    } else {
      half = Eigen::Vector2d::Constant(p.cylinder()->radius);
      disc = true;
    }
    Structure s{"stacked", {}, {support.id}, true};
    const double type = uniform(rng_, 0.0, 1.0);
    Primitive part;
    double reach;  // how far the part's centre may be from the support's centre (along each axis)
    const double yaw = uniform(rng_, -kPi, kPi);
    if (type < 0.6) {
      const double a = extent(0.02, std::max(0.02, 2.0 * half.x() * uniform(rng_, 0.5, 1.2)));
      const double b = extent(0.02, std::max(0.02, 2.0 * half.y() * uniform(rng_, 0.5, 1.2)));
      const double c = extent(0.02, std::min(0.25, 2.5 * std::min(a, b)));
      part = makeBox({a, b, c}, {0, 0, 0.5 * c}, yawRotation(yaw));
      reach = 0.8;
    } else if (type < 0.85) {
      const double r = 0.5 * extent(0.02, std::max(0.02, 2.0 * half.minCoeff()));
      const double h = extent(0.02, std::min(0.25, 8.0 * r));
      part = makeUprightCylinder(r, h, {0, 0, 0.5 * h});
      reach = 0.8;
    } else {
      Sphere sphere;
      sphere.radius = 0.5 * extent(0.02, std::min(0.10, 2.0 * half.minCoeff()));
      sphere.center = {0, 0, sphere.radius};
      part = sphere;
      reach = 0.5;
    }
    // The part's centre of mass over the support's top (shrunk by `reach`).
    Eigen::Vector2d offset(uniform(rng_, -reach, reach) * half.x(),
                           uniform(rng_, -reach, reach) * half.y());
    if (disc && offset.norm() > reach * half.x()) offset *= reach * half.x() / offset.norm();
    const Eigen::Vector3d c = p.center();
    const Eigen::Vector3d shift =
        Eigen::Vector3d(c.x(), c.y(), top) + R * Eigen::Vector3d(offset.x(), offset.y(), 0.0);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = shift;
    s.parts_S.push_back(part.transformed(X));
    *out = s;
    return true;
  }

  /// A plank across two pillars of one height, in S (the bridge along x).
  Structure bridge() {
    Structure s{"bridge", {}, {}, false};
    const double h = extent(0.04, 0.15);
    const bool boxes = chance(rng_, 0.6);
    const double length = extent(0.14, 0.30);
    // Pillar extent w along x; the plank reaches a fraction u of each pillar's top.
    double w = boxes ? extent(0.03, 0.08) : 2.0 * 0.5 * extent(0.04, 0.08);
    const double u = uniform(rng_, 0.5, 1.0);
    double gap = length - 2.0 * w * u;
    if (gap < 0.04) {
      gap = 0.04;
      w = (length - gap) / (2.0 * u);
    }
    const double pillar_x = 0.5 * gap + 0.5 * w;
    for (double side : {-1.0, 1.0}) {
      if (boxes) {
        const double depth = extent(0.04, 0.12);
        s.parts_S.push_back(
            makeBox({w, depth, h}, {side * pillar_x, 0, 0.5 * h}, Eigen::Quaterniond::Identity()));
      } else {
        s.parts_S.push_back(makeUprightCylinder(0.5 * w, h, {side * pillar_x, 0, 0.5 * h}));
      }
    }
    const double t = extent(0.01, 0.03), width = extent(0.04, 0.12);
    s.parts_S.push_back(
        makeBox({length, width, t}, {0, 0, h + 0.5 * t}, Eigen::Quaterniond::Identity()));
    return s;
  }

  /// A plank leaning against a box's side: against an existing upright box (fixed pose) or a
  /// new wall box (in S).
  bool leaning(bool allow_new_wall, Structure* out) {
    std::vector<int> walls;
    for (int i = 0; i < count(); ++i) {
      const Primitive& p = scene_.objects[static_cast<std::size_t>(i)].primitive;
      if (p.box() != nullptr && flatTop(p) && p.box()->size.z() >= 0.08 &&
          p.bounds().min().z() < 1e-6) {
        walls.push_back(i);
      }
    }
    Structure s{"leaning", {}, {}, false};
    Box wall;
    if (!walls.empty() && (!allow_new_wall || chance(rng_, 0.5))) {
      const int index = walls[static_cast<std::size_t>(
          std::uniform_int_distribution<int>(0, static_cast<int>(walls.size()) - 1)(rng_))];
      wall = *scene_.objects[static_cast<std::size_t>(index)].primitive.box();
      s.exempt_ids.push_back(scene_.objects[static_cast<std::size_t>(index)].id);
      s.fixed_pose = true;
    } else if (allow_new_wall) {
      const double a = extent(0.05, 0.20), b = extent(0.10, 0.30), c = extent(0.12, 0.30);
      wall = makeBox({a, b, c}, {0, 0, 0.5 * c}, Eigen::Quaterniond::Identity());
      s.parts_S.push_back(wall);
    } else {
      return false;
    }
    // One of the wall's four sides: outward normal n, tangent u, half depth d, half width.
    const int face = std::uniform_int_distribution<int>(0, 3)(rng_);
    const Eigen::Matrix3d R_W = wall.R_CB.normalized().toRotationMatrix();
    const int axis = face % 2;  // 0: local x, 1: local y
    const double sign = face < 2 ? 1.0 : -1.0;
    Eigen::Vector3d n = sign * R_W.col(axis);
    n.z() = 0.0;
    n.normalize();
    const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d u = z.cross(n);
    const double d = 0.5 * wall.size[axis];
    const double face_width = wall.size[1 - axis];
    const double height = wall.size.z();
    const double alpha = uniform(rng_, 10.0, 35.0) * kPi / 180.0;
    const double t = extent(0.01, 0.03);
    const double width = extent(0.04, std::min(0.15, face_width));
    const double max_length = std::min(options_.max_size, (height - 0.01) / std::cos(alpha));
    if (max_length < 0.08) return false;
    const double L = uniform(rng_, 0.08, max_length);
    const double s_offset = uniform(rng_, -0.5, 0.5) * std::max(0.0, face_width - width);
    Eigen::Matrix3d R_P;
    R_P.col(0) = std::cos(alpha) * n + std::sin(alpha) * z;
    R_P.col(1) = u;
    R_P.col(2) = -std::sin(alpha) * n + std::cos(alpha) * z;
    const Eigen::Vector3d c_wall(wall.center.x(), wall.center.y(), 0.0);
    const Eigen::Vector3d center =
        c_wall + (d + 0.001 + 0.5 * t * std::cos(alpha) + 0.5 * L * std::sin(alpha)) * n +
        s_offset * u + (0.5 * t * std::sin(alpha) + 0.5 * L * std::cos(alpha)) * z;
    s.parts_S.push_back(makeBox({t, width, L}, center, Eigen::Quaterniond(R_P)));
    *out = s;
    return true;
  }

  /// A plank overhanging a pillar (it would tip alone) held down by a block on its other end,
  /// in S (the overhang towards +x). False when the drawn sizes admit no stable counterweight.
  bool topDown(Structure* out) {
    const double density = options_.physics.density;
    for (int tries = 0; tries < 50; ++tries) {
      const double a = extent(0.05, 0.12), b = extent(0.06, 0.15), h = extent(0.05, 0.15);
      const double t = extent(0.015, 0.03), w = extent(0.05, 0.12);
      const double L = extent(std::max(0.15, a + 0.08), 0.30);
      // Plank centre beyond the pillar's edge a/2, its near end over the pillar's far edge.
      const double e = uniform(rng_, 0.5 * a + 0.01, 0.5 * a + 0.06);
      if (e - 0.5 * L > -0.5 * a) continue;
      const double bx = extent(0.03, 0.07), by = w * uniform(rng_, 0.6, 1.0);
      const double bh = extent(0.04, 0.15);
      // The block on the plank, left of the tipping edge x = a/2 and over the pillar.
      const double lo = std::max(e - 0.5 * L + 0.5 * bx, -0.5 * a);
      const double hi = 0.5 * a - 0.5 * bx;
      if (hi <= lo) continue;
      const double xb = uniform(rng_, lo, hi);
      const double m_plank = density * L * w * t;
      const double m_block = density * bx * by * bh;
      const double tipping = m_plank * (e - 0.5 * a);
      const double restoring = m_block * (0.5 * a - xb);
      const double com = (m_plank * e + m_block * xb) / (m_plank + m_block);
      if (restoring < 1.5 * tipping || com > 0.5 * a - 0.01 || com < -0.5 * a + 0.01) continue;
      Structure s{"top-down", {}, {}, false};
      s.parts_S.push_back(makeBox({a, b, h}, {0, 0, 0.5 * h}, Eigen::Quaterniond::Identity()));
      s.parts_S.push_back(makeBox({L, w, t}, {e, 0, h + 0.5 * t}, Eigen::Quaterniond::Identity()));
      s.parts_S.push_back(
          makeBox({bx, by, bh}, {xb, 0, h + t + 0.5 * bh}, Eigen::Quaterniond::Identity()));
      *out = s;
      return true;
    }
    return false;
  }

  /// Places the structure (at a random position and yaw unless its pose is fixed) where its
  /// parts overlap nothing (except its exempt supports); false after placement_tries.
  bool place(const Structure& s) {
    const int tries = s.fixed_pose ? 1 : options_.placement_tries;
    for (int k = 0; k < tries; ++k) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      if (!s.fixed_pose) {
        X.linear() = yawRotation(uniform(rng_, -kPi, kPi)).toRotationMatrix();
        X.translation() = Eigen::Vector3d(uniform(rng_, -hx_, hx_), uniform(rng_, -hy_, hy_), 0);
      }
      std::vector<Primitive> parts;
      for (const Primitive& p : s.parts_S) parts.push_back(p.transformed(X));
      if (fits(parts, s.exempt_ids)) {
        for (const Primitive& p : parts) {
          scene_.objects.push_back(SceneObject{next_id_++, p});
        }
        structures_.push_back(s.kind);
        return true;
      }
    }
    return false;
  }

  const std::vector<std::string>& structures() const { return structures_; }

 private:
  static bool flatTop(const Primitive& p) {
    if (const Box* box = p.box()) {
      return std::abs((box->R_CB * Eigen::Vector3d::UnitZ()).z()) > 1.0 - 1e-9;
    }
    if (const Cylinder* cylinder = p.cylinder()) return std::abs(cylinder->axis.z()) > 1.0 - 1e-9;
    return false;
  }

  bool fits(const std::vector<Primitive>& parts, const std::vector<int>& exempt) const {
    const double tolerance = 0.001;
    for (const Primitive& p : parts) {
      const Eigen::AlignedBox3d bounds = p.bounds();
      if (bounds.min().z() < -1e-6) return false;
      // Over the table with a margin.
      for (double x : {bounds.min().x(), bounds.max().x()}) {
        for (double y : {bounds.min().y(), bounds.max().y()}) {
          if (!scene_.table.containsProjection(Eigen::Vector3d(x, y, 0), -0.05)) return false;
        }
      }
      const Obb obb = obbOf(p);
      for (const SceneObject& other : scene_.objects) {
        if (std::find(exempt.begin(), exempt.end(), other.id) != exempt.end()) continue;
        if (overlaps(obb, obbOf(other.primitive), tolerance)) return false;
      }
    }
    // Parts of one structure touch by design but must not overlap each other.
    for (std::size_t i = 0; i < parts.size(); ++i) {
      for (std::size_t j = i + 1; j < parts.size(); ++j) {
        if (overlaps(obbOf(parts[i]), obbOf(parts[j]), tolerance)) return false;
      }
    }
    return true;
  }

  const SceneGeneratorOptions& options_;
  Rng& rng_;
  Scene scene_;
  int next_id_ = 2;
  double hx_ = 0.3, hy_ = 0.2;
  std::vector<std::string> structures_;
};

/// Draws the structures of one scene; false when it could not reach the object count.
bool drawScene(Draft& draft, int object_count, const SceneGeneratorOptions& options, Rng& rng) {
  const double weights[5] = {options.weight_single, options.weight_stacked, options.weight_bridge,
                             options.weight_leaning, options.weight_top_down};
  int failures = 0;
  while (draft.count() < object_count) {
    if (failures > 50) return false;
    const int remaining = object_count - draft.count();
    const int kind = std::discrete_distribution<int>(std::begin(weights), std::end(weights))(rng);
    Structure s;
    bool made = false;
    switch (kind) {
      case 0:
        s = draft.single();
        made = true;
        break;
      case 1:
        made = draft.stacked(&s);
        break;
      case 2:
        if (remaining >= 3) {
          s = draft.bridge();
          made = true;
        }
        break;
      case 3:
        made = draft.leaning(remaining >= 2, &s);
        break;
      default:
        made = remaining >= 3 && draft.topDown(&s);
        break;
    }
    if (!made || static_cast<int>(s.parts_S.size()) > remaining || !draft.place(s)) ++failures;
  }
  return true;
}

/// Why a settled scene is not usable, or empty.
std::string rejectReason(const Scene& settled, const SettleSummary& summary) {
  if (!summary.at_rest) return "did not come to rest";
  for (const SceneObject& object : settled.objects) {
    const Eigen::Vector3d c = object.primitive.center();
    if (c.z() < 0.0 || !settled.table.containsProjection(c)) return "an object left the table";
  }
  return {};
}

}  // namespace

bool SceneGeneratorOptions::isValid(std::string* why) const {
  if (min_objects < 1 || max_objects < min_objects || max_objects > 64) {
    return fail(why, "scene generator needs 1 <= min_objects <= max_objects <= 64");
  }
  if (!std::isfinite(min_size) || !std::isfinite(max_size) || min_size <= 0.0 ||
      max_size < min_size || max_size > 1.0) {
    return fail(why, "scene generator needs 0 < min_size <= max_size <= 1 m");
  }
  const double weights[5] = {weight_single, weight_stacked, weight_bridge, weight_leaning,
                             weight_top_down};
  double total = 0.0;
  for (double w : weights) {
    if (!finiteNonNegative(w)) return fail(why, "scene generator weights must be >= 0");
    total += w;
  }
  if (weight_single <= 0.0) {
    return fail(why, "scene generator weight_single must be positive (every scene needs it)");
  }
  if (total <= 0.0) return fail(why, "scene generator weights are all zero");
  if (min_visible_pixels < 0 || camera_tries < 1) {
    return fail(why, "scene generator needs min_visible_pixels >= 0 and camera_tries >= 1");
  }
  if (max_attempts < 1 || placement_tries < 1) {
    return fail(why, "scene generator max_attempts and placement_tries must be positive");
  }
  if (!std::isfinite(camera_min_distance) || camera_min_distance <= 0.0 ||
      !std::isfinite(camera_max_distance) || camera_max_distance < camera_min_distance) {
    return fail(why, "scene generator needs 0 < camera_min_distance <= camera_max_distance");
  }
  if (!std::isfinite(camera_min_tilt) || !std::isfinite(camera_max_tilt) || camera_min_tilt < 0.0 ||
      camera_max_tilt < camera_min_tilt || camera_max_tilt >= kPi / 2) {
    return fail(why, "scene generator needs 0 <= camera_min_tilt <= camera_max_tilt < pi/2");
  }
  std::string physics_why;
  if (!physics.isValid(&physics_why)) return fail(why, physics_why);
  return true;
}

Eigen::Isometry3d sampleCameraPose(const Scene& scene_W, const SceneGeneratorOptions& options,
                                   Rng& rng) {
  Eigen::AlignedBox3d all;
  for (const SceneObject& object : scene_W.objects) all.extend(object.primitive.bounds());
  if (all.isEmpty()) all.extend(Eigen::Vector3d::Zero());
  const Eigen::Vector3d target(all.center().x(), all.center().y(), 0.5 * all.center().z());
  double radius = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p = all.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner));
    radius = std::max(radius, (p - target).norm());
  }
  // The bounding sphere fits in the cone of the vertical field of view at distance r / sin.
  const CameraIntrinsics intrinsics;
  const double half_fov = std::atan((0.5 * intrinsics.height) / intrinsics.fy);
  const double fit = std::min(radius / std::sin(half_fov), options.camera_max_distance);
  const double distance =
      uniform(rng, std::max(options.camera_min_distance, fit), options.camera_max_distance);
  const double tilt = uniform(rng, options.camera_min_tilt, options.camera_max_tilt);
  const double azimuth = uniform(rng, -kPi, kPi);
  const Eigen::Vector3d eye =
      target + distance * Eigen::Vector3d(std::sin(tilt) * std::cos(azimuth),
                                          std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
  return lookAt(eye, target);
}

GeneratedScene generateScene(const SceneGeneratorOptions& options, Rng& rng) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("generateScene: " + why);
  std::string last_reason = "no attempt";
  for (int attempt = 1; attempt <= options.max_attempts; ++attempt) {
    const int object_count =
        std::uniform_int_distribution<int>(options.min_objects, options.max_objects)(rng);
    Draft draft(options, object_count, rng);
    if (!drawScene(draft, object_count, options, rng)) {
      last_reason = "could not place " + std::to_string(object_count) + " objects";
      continue;
    }
    SettleSummary summary;
    const Scene settled = settle(draft.scene(), options.physics, &summary);
    last_reason = rejectReason(settled, summary);
    if (!last_reason.empty()) continue;
    RemovalSupportTruth truth = supportByRemoval(settled, options.physics);
    if (truth.baseline.displacement > 0.2 * options.physics.move_threshold ||
        truth.baseline.rotation > 0.2 * options.physics.turn_threshold) {
      last_reason = "the settled scene still moves";
      continue;
    }
    GeneratedScene result;
    result.scene_W = settled;
    result.truth = std::move(truth);
    result.structures = draft.structures();
    std::vector<std::string> distinct;
    for (const std::string& s : result.structures) {
      if (std::find(distinct.begin(), distinct.end(), s) == distinct.end()) distinct.push_back(s);
    }
    for (std::size_t i = 0; i < distinct.size(); ++i) {
      result.category += (i ? ", " : "") + distinct[i];
    }
    result.attempts = attempt;
    result.settle_time = summary.time;
    // A viewpoint from which every object is seen.
    RenderOptions exact;
    exact.noise = false;
    exact.quantize = false;
    result.min_visible_pixels = -1;
    for (int k = 0; k < options.camera_tries; ++k) {
      const Eigen::Isometry3d X_WC = sampleCameraPose(settled, options, rng);
      const PointCloud cloud = renderScene(settled, X_WC, CameraIntrinsics{}, exact, rng);
      std::map<std::uint32_t, int> pixels;
      for (const SceneObject& object : settled.objects) pixels[mosdLabel(object.id)] = 0;
      for (std::uint32_t label : cloud.labels) {
        auto it = pixels.find(label);
        if (it != pixels.end()) ++it->second;
      }
      int least = std::numeric_limits<int>::max();
      for (const auto& [label, count] : pixels) least = std::min(least, count);
      if (least > result.min_visible_pixels) {
        result.min_visible_pixels = least;
        result.X_WC = X_WC;
      }
      if (least >= options.min_visible_pixels) break;
    }
    return result;
  }
  throw InputError("generateScene: no scene came to rest in " +
                   std::to_string(options.max_attempts) + " attempts (last: " + last_reason + ")");
}

}  // namespace cairn::synthetic
