#include "cairn/checker/path_collision_check.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <memory>
#include <set>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/core/limits.h"
#include "cairn/core/primitive_extent.h"
#include "cairn/planner/pose_path.h"

namespace cairn::checker {
namespace {

using planner::GraspAction;
using planner::GraspActionKind;
using planner::Hand;
using planner::OrientedBox;

/// `p` grown by `delta` m on every side (negative: shrunk, never below 1 mm): the inflation
/// convention of cairn/planner/planning_scene.h.
Primitive grown(const Primitive& p, double delta) {
  constexpr double kMin = 1e-3;
  if (const Box* b = p.box()) {
    Box o = *b;
    o.size = (o.size.array() + 2.0 * delta).cwiseMax(kMin);
    return o;
  }
  if (const Cylinder* c = p.cylinder()) {
    Cylinder o = *c;
    o.radius = std::max(kMin, o.radius + delta);
    o.height = std::max(kMin, o.height + 2.0 * delta);
    return o;
  }
  Sphere o = *p.sphere();
  o.radius = std::max(kMin, o.radius + delta);
  return o;
}

/// One convex body for FCL with its world bounds (for a cheap broad phase).
struct Body {
  std::string name;
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  fcl::Transform3d X = fcl::Transform3d::Identity();
  Eigen::AlignedBox3d bounds;
};

Body bodyOf(const Primitive& p, std::string name) {
  Body b;
  b.name = std::move(name);
  if (const Box* box = p.box()) {
    b.geometry = std::make_shared<fcl::Boxd>(box->size);
    b.X.linear() = box->R_CB.normalized().toRotationMatrix();
    b.X.translation() = box->center;
  } else if (const Cylinder* c = p.cylinder()) {
    b.geometry = std::make_shared<fcl::Cylinderd>(c->radius, c->height);
    b.X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), c->axis.normalized())
                       .toRotationMatrix();
    b.X.translation() = c->center;
  } else {
    b.geometry = std::make_shared<fcl::Sphered>(p.sphere()->radius);
    b.X.translation() = p.sphere()->center;
  }
  b.bounds = p.bounds();
  return b;
}

Eigen::AlignedBox3d boundsOf(const OrientedBox& box) {
  const Eigen::Matrix3d R = box.X_CB.linear();
  const Eigen::Vector3d half = 0.5 * (R.cwiseAbs() * box.size);
  return Eigen::AlignedBox3d(box.X_CB.translation() - half, box.X_CB.translation() + half);
}

Body bodyOf(const OrientedBox& box, std::string name) {
  Body b;
  b.name = std::move(name);
  b.geometry = std::make_shared<fcl::Boxd>(box.size);
  b.X = box.X_CB;
  b.bounds = boundsOf(box);
  return b;
}

bool collide(const Body& a, const Body& b) {
  if (!a.bounds.intersects(b.bounds)) return false;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(a.geometry.get(), a.X, b.geometry.get(), b.X, request, result);
  return result.isCollision();
}

double lowestHeight(const OrientedBox& box, const Table& table) {
  const Eigen::Matrix3d R = box.X_CB.linear();
  return table.height(box.X_CB.translation()) -
         0.5 * (R.transpose() * table.normal).cwiseAbs().dot(box.size);
}

std::string fmt(double v, int precision = 3) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

const char* partName(int i) { return i == 0 ? "palm" : (i == 1 ? "finger +y" : "finger -y"); }

}  // namespace

std::vector<Eigen::Isometry3d> densePoses(const std::vector<Eigen::Isometry3d>& path,
                                          const CollisionCheckOptions& options) {
  std::vector<Eigen::Isometry3d> out;
  if (path.empty()) return out;
  // Count first, then allocate: a waypoint 1000 km away at 5 mm steps would be 2e8 poses.
  limits::requireAtMost(path.size(), limits::kMaxPathWaypoints, "kMaxPathWaypoints",
                        "path waypoints");
  auto partsOf = [&](std::size_t k) {
    const Eigen::Isometry3d& a = path[k - 1];
    const Eigen::Isometry3d& b = path[k];
    const double dp = (b.translation() - a.translation()).norm();
    const double dr = planner::rotationAngle(a, b);
    return std::max({1.0, std::ceil(dp / options.max_translation_step - 1e-12),
                     std::ceil(dr / options.max_rotation_step - 1e-12)});
  };
  double total = 1.0;
  for (std::size_t k = 1; k < path.size(); ++k) total += partsOf(k);
  if (!(total <= static_cast<double>(limits::kMaxDensePoses))) {
    throw InputError("a path of " + std::to_string(path.size()) + " waypoints needs " +
                     (std::isfinite(total) ? std::to_string(static_cast<long long>(std::min(
                                                 total, 9.2e18)))
                                           : std::string("infinitely many")) +
                     " checked poses at the collision step, more than the limit of " +
                     std::to_string(limits::kMaxDensePoses) +
                     " (cairn::limits::kMaxDensePoses): a waypoint far off, or a tiny --step-mm");
  }
  out.reserve(static_cast<std::size_t>(total));
  out.push_back(path.front());
  for (std::size_t k = 1; k < path.size(); ++k) {
    const int n = static_cast<int>(partsOf(k));
    for (int i = 1; i < n; ++i) {
      out.push_back(planner::interpolatePose(path[k - 1], path[k], double(i) / n));
    }
    out.push_back(path[k]);
  }
  return out;
}

std::vector<ActionCollision> checkScheduleCollisions(const planner::GraspSchedule& schedule,
                                                     const planner::PlanningScene& scene,
                                                     const planner::HandModel& hands,
                                                     const CollisionCheckOptions& options) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("plan check: " + why);
  const double max_open = hands.gripper().max_opening;
  std::array<Eigen::Isometry3d, planner::kHandCount> where = {hands.homePose(Hand::kLeft),
                                                              hands.homePose(Hand::kRight)};
  std::array<double, planner::kHandCount> hand_opening = {max_open, max_open};
  std::set<int> removed;

  std::vector<ActionCollision> out;
  for (std::size_t ai = 0; ai < schedule.actions.size(); ++ai) {
    const GraspAction& a = schedule.actions[ai];
    if (!a.planned) break;
    const int own = scene.indexOf(a.object_id);
    throwInputErrorUnless(own >= 0, "schedule action " + std::to_string(ai) + ": object " +
                                        std::to_string(a.object_id) +
                                        " is not an object of the scene");
    ActionCollision result;
    result.action = static_cast<int>(ai);
    const int h = static_cast<int>(a.hand);
    const int other = static_cast<int>(planner::otherHand(a.hand));
    const bool lifting = a.kind == GraspActionKind::kLift;
    const bool grasping = a.kind == GraspActionKind::kGrasp || lifting;
    const double opening = grasping && a.opening > 0.0 ? a.opening : max_open;
    auto report = [&](const std::string& problem) {
      result.free = false;
      result.problem = problem;
    };

    // Where the path starts and where it ends.
    if (a.path.empty()) {
      report("the path has no waypoints");
    } else {
      const double gap = (a.path.front().translation() - where[h].translation()).norm();
      const double turn = planner::rotationAngle(a.path.front(), where[h]);
      if (gap > options.continuity_tolerance || turn > options.continuity_tolerance) {
        report("the path starts " + fmt(gap) + " m and " + fmt(turn * 180.0 / 3.14159265358979323846, 1) +
               " deg away from where the " + planner::toString(a.hand) + " hand is");
      }
    }

    if (result.free) {
      // Obstacles of this action.
      std::vector<Body> hand_obstacles, carried_obstacles;
      for (const planner::PlanningObject& o : scene.objects) {
        if (removed.count(o.id)) continue;
        if (lifting && o.id == a.object_id) continue;
        const std::string name = "object " + std::to_string(o.id);
        const bool target = o.id == a.object_id;
        hand_obstacles.push_back(
            bodyOf(target ? o.primitive : grown(o.primitive, o.inflation), name));
        carried_obstacles.push_back(bodyOf(o.primitive, name));
      }
      const std::string other_name =
          std::string("the ") + planner::toString(planner::otherHand(a.hand)) + " hand";
      for (const OrientedBox& b : hands.collisionBoxes(where[other], hand_opening[other])) {
        hand_obstacles.push_back(bodyOf(b, other_name));
        carried_obstacles.push_back(bodyOf(b, other_name));
      }
      std::optional<Primitive> carried_H;
      if (lifting) {
        carried_H = grown(scene.objects[own].primitive, -options.carried_shrink)
                        .transformed(a.path.front().inverse());
      }

      std::vector<Eigen::Isometry3d> poses;
      try {
        poses = densePoses(a.path, options);
      } catch (const InputError& e) {
        throw InputError("schedule action " + std::to_string(ai) + ": " + e.what());
      }
      double along = 0.0;
      for (std::size_t k = 0; k < poses.size() && result.free; ++k) {
        const Eigen::Isometry3d& X = poses[k];
        if (k > 0) along += (X.translation() - poses[k - 1].translation()).norm();
        ++result.poses_checked;
        const std::string at = "pose " + std::to_string(k) + "/" + std::to_string(poses.size()) +
                               " (" + fmt(along) + " m along the path)";
        const std::string ws = hands.workspaceProblem(a.hand, X);
        if (!ws.empty()) {
          report(at + ": outside the workspace: " + ws);
          break;
        }
        const auto boxes = hands.collisionBoxes(X, opening, options.hand_margin);
        for (int part = 0; part < 3 && result.free; ++part) {
          if (lowestHeight(boxes[part], scene.table) < 0.0) {
            report(at + ": the hand's " + partName(part) + " is below the table (" +
                   fmt(-lowestHeight(boxes[part], scene.table) * 1000.0, 1) + " mm)");
            break;
          }
          const Body body = bodyOf(boxes[part], "hand");
          for (const Body& o : hand_obstacles) {
            if (collide(body, o)) {
              report(at + ": the hand's " + partName(part) + " hits " + o.name);
              break;
            }
          }
        }
        if (result.free && carried_H) {
          const Primitive carried = carried_H->transformed(X);
          const double low = lowestHeightAbove(carried, scene.table);
          if (low < 0.0) {
            report(at + ": the carried object " + std::to_string(a.object_id) +
                   " is below the table (" + fmt(-low * 1000.0, 1) + " mm)");
            break;
          }
          const Body body = bodyOf(carried, "carried");
          for (const Body& o : carried_obstacles) {
            if (collide(body, o)) {
              report(at + ": the carried object " + std::to_string(a.object_id) + " hits " +
                     o.name);
              break;
            }
          }
        }
      }
    }

    // Execute the action (also after a problem, so later actions are checked as scheduled).
    if (!a.path.empty()) where[h] = a.path.back();
    switch (a.kind) {
      case GraspActionKind::kBrace:
        hand_opening[h] = a.opening > 0.0 ? a.opening : max_open;
        break;
      case GraspActionKind::kGrasp:
        hand_opening[h] = opening;
        break;
      case GraspActionKind::kLift:
        hand_opening[h] = max_open;
        removed.insert(a.object_id);
        break;
      case GraspActionKind::kRelease:
        hand_opening[h] = max_open;
        break;
    }
    out.push_back(std::move(result));
  }
  return out;
}

}  // namespace cairn::checker
