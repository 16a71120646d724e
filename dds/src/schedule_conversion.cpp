#include "cairn/dds/schedule_conversion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "cairn/core/error.h"
#include "cairn/core/limits.h"
#include "cairn/planner/pose_path.h"

namespace cairn::dds {
namespace {

namespace ac = cairn_msgs::msg::GraspAction_Constants;
using planner::GraspAction;
using planner::GraspActionKind;
using planner::Hand;

constexpr std::size_t kMaxWaypoints = limits::kMaxPathWaypoints;

geometry_msgs::msg::Pose poseMsg(const Eigen::Isometry3d& X) {
  geometry_msgs::msg::Pose p;
  p.position().x(X.translation().x());
  p.position().y(X.translation().y());
  p.position().z(X.translation().z());
  const Eigen::Quaterniond q(X.linear());
  p.orientation().w(q.w());
  p.orientation().x(q.x());
  p.orientation().y(q.y());
  p.orientation().z(q.z());
  return p;
}

Eigen::Isometry3d poseOf(const geometry_msgs::msg::Pose& p, const std::string& field) {
  const Eigen::Vector3d t(p.position().x(), p.position().y(), p.position().z());
  Eigen::Quaterniond q(p.orientation().w(), p.orientation().x(), p.orientation().y(),
                       p.orientation().z());
  throwInputErrorUnless(t.allFinite() && q.coeffs().allFinite(),
                        field + ": pose is not finite");
  throwInputErrorUnless(q.norm() > 1e-9, field + ": zero quaternion");
  q.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = t;
  return X;
}

std::uint8_t actionCode(GraspActionKind k) {
  switch (k) {
    case GraspActionKind::kBrace: return ac::BRACE;
    case GraspActionKind::kGrasp: return ac::GRASP;
    case GraspActionKind::kLift: return ac::LIFT;
    case GraspActionKind::kRelease: return ac::RELEASE;
  }
  return ac::GRASP;
}

/// Width of a primitive between two parallel planes with unit normal n (its extent along n), m.
double widthAlong(const Primitive& p, const Eigen::Vector3d& n) {
  if (const Box* b = p.box()) {
    const Eigen::Matrix3d R = b->R_CB.normalized().toRotationMatrix();
    return (R.transpose() * n).cwiseAbs().dot(b->size);
  }
  if (const Cylinder* c = p.cylinder()) {
    const double ca = std::min(1.0, std::abs(c->axis.normalized().dot(n)));
    return 2.0 * c->radius * std::sqrt(std::max(0.0, 1.0 - ca * ca)) + c->height * ca;
  }
  return 2.0 * p.sphere()->radius;
}

planner::PlanningFailure failureOf(const std::string& reason) {
  if (reason.find("unreachable") != std::string::npos ||
      reason.find("workspace") != std::string::npos) {
    return planner::PlanningFailure::kUnreachable;
  }
  if (reason.find("time budget") != std::string::npos ||
      reason.find("no path") != std::string::npos) {
    return planner::PlanningFailure::kTimeBudget;
  }
  return planner::PlanningFailure::kNoCollisionFreeGrasp;
}

}  // namespace

cairn_msgs::msg::GraspSchedule toMsg(const planner::GraspSchedule& schedule,
                                     const MessageHeader& header, std::uint32_t request_id) {
  cairn_msgs::msg::GraspSchedule msg;
  msg.header(toMsg(header));
  msg.request_id(request_id);
  for (const GraspAction& a : schedule.actions) {
    cairn_msgs::msg::GraspAction m;
    m.hand(a.hand == Hand::kLeft ? ac::LEFT : ac::RIGHT);
    m.action(actionCode(a.kind));
    m.object_id(a.object_id);
    m.grasp_pose(poseMsg(a.pose));
    for (const Eigen::Isometry3d& X : a.path) m.path().push_back(poseMsg(X));
    m.planning_time(a.planning_time);
    m.expected_success(a.expected_success);
    m.planned(a.planned);
    m.reason(a.reason);
    msg.actions().push_back(std::move(m));
  }
  msg.complete(schedule.complete);
  return msg;
}

ScheduleMessage fromMsg(const cairn_msgs::msg::GraspSchedule& msg, const MessageLimits& limits,
                        const ScheduleContext& context) {
  const std::string what = "GraspSchedule: ";
  const std::string problem = context.scene.problem();
  throwInputErrorUnless(problem.empty(), what + "the scene of the schedule: " + problem);
  std::string why;
  if (!context.candidates.isValid(&why)) throw InputError(what + "grasp candidate options: " + why);
  const planner::HandModel hands(context.scene.table, context.scene.gravity, context.hands);
  const planner::GripperGeometry& g = hands.gripper();

  ScheduleMessage out;
  out.header = fromMsg(msg.header(), limits);
  out.request_id = msg.request_id();
  planner::GraspSchedule& s = out.schedule;
  s.source = out.header.source;
  s.X_CR = hands.X_CR();
  s.objects = context.scene.objectIds();
  s.complete = msg.complete();
  throwInputErrorUnless(msg.actions().size() <= std::size_t{limits.max_steps} * 8,
                        what + std::to_string(msg.actions().size()) + " actions, more than " +
                            std::to_string(std::size_t{limits.max_steps} * 8));

  int step = 0;
  std::array<int, planner::kHandCount> holding{-1, -1};
  std::array<double, planner::kHandCount> grasp_opening{g.max_opening, g.max_opening};
  std::set<int> lifted;
  int last_lifted = -1;
  bool unplanned = false;
  const Eigen::Vector3d down = -hands.up_C();
  for (std::size_t i = 0; i < msg.actions().size(); ++i) {
    const cairn_msgs::msg::GraspAction& m = msg.actions()[i];
    const std::string field = what + "actions[" + std::to_string(i) + "]";
    GraspAction a;
    throwInputErrorUnless(m.hand() == ac::LEFT || m.hand() == ac::RIGHT,
                          field + ".hand: unknown code " + std::to_string(m.hand()));
    a.hand = m.hand() == ac::LEFT ? Hand::kLeft : Hand::kRight;
    switch (m.action()) {
      case ac::BRACE: a.kind = GraspActionKind::kBrace; break;
      case ac::GRASP: a.kind = GraspActionKind::kGrasp; break;
      case ac::LIFT: a.kind = GraspActionKind::kLift; break;
      case ac::RELEASE: a.kind = GraspActionKind::kRelease; break;
      default:
        throw InputError(field + ".action: unknown code " + std::to_string(m.action()));
    }
    a.object_id = m.object_id();
    const int k = context.scene.indexOf(a.object_id);
    throwInputErrorUnless(k >= 0, field + ".object_id: " + std::to_string(a.object_id) +
                                      " is not an object of the scene (unknown id)");
    a.pose = poseOf(m.grasp_pose(), field + ".grasp_pose");
    throwInputErrorUnless(m.path().size() <= kMaxWaypoints,
                          field + ".path: more than " + std::to_string(kMaxWaypoints) +
                              " waypoints");
    for (std::size_t w = 0; w < m.path().size(); ++w) {
      a.path.push_back(poseOf(m.path()[w], field + ".path[" + std::to_string(w) + "]"));
    }
    throwInputErrorUnless(std::isfinite(m.planning_time()) && m.planning_time() >= 0.0,
                          field + ".planning_time: not a finite time >= 0");
    a.planning_time = m.planning_time();
    throwInputErrorUnless(std::isfinite(m.expected_success()) && m.expected_success() >= 0.0 &&
                              m.expected_success() <= 1.0,
                          field + ".expected_success: not a probability in [0, 1]");
    a.expected_success = m.expected_success();
    throwInputErrorUnless(m.reason().size() <= limits.max_string,
                          field + ".reason: longer than " + std::to_string(limits.max_string));
    a.reason = m.reason();
    a.planned = m.planned();
    throwInputErrorUnless(!a.planned || !a.path.empty(), field + ".path: a planned action "
                                                                 "without waypoints");
    if (!a.planned) {
      a.failure = failureOf(a.reason);
      unplanned = true;
    }

    // What the message does not carry (see the file comment).
    const int h = static_cast<int>(a.hand);
    // A release follows the lift of its step (grasp_schedule.h): it belongs to that step.
    a.step = a.kind == GraspActionKind::kRelease && step > 0 ? step - 1 : step;
    switch (a.kind) {
      case GraspActionKind::kBrace:
      case GraspActionKind::kRelease:
        a.grasp = planner::GraspKind::kBrace;
        a.opening = g.max_opening;
        if (a.planned) holding[h] = a.kind == GraspActionKind::kBrace ? a.object_id : -1;
        break;
      case GraspActionKind::kGrasp: {
        const planner::PlanningObject& o = context.scene.objects[k];
        const Eigen::Vector3d y = a.pose.linear().col(1).normalized();
        const double width = widthAlong(o.primitive, y);
        a.opening = std::clamp(width + 2.0 * (o.inflation + context.candidates.finger_clearance),
                               g.min_opening, g.max_opening);
        grasp_opening[h] = a.opening;
        a.grasp = a.pose.linear().col(2).dot(down) >= std::cos(3.14159265358979323846 / 4.0)
                      ? planner::GraspKind::kTop
                      : planner::GraspKind::kSide;
        break;
      }
      case GraspActionKind::kLift:
        a.opening = grasp_opening[h];
        a.grasp = a.pose.linear().col(2).dot(down) >= std::cos(3.14159265358979323846 / 4.0)
                      ? planner::GraspKind::kTop
                      : planner::GraspKind::kSide;
        if (a.planned) {
          if (holding[h] == a.object_id) holding[h] = -1;
          lifted.insert(a.object_id);
          last_lifted = a.object_id;
          ++step;
        }
        break;
    }
    if (a.planned) a.path_length = planner::pathLength(a.path, hands.radius());
    s.actions.push_back(std::move(a));
  }
  s.steps_planned = step;
  s.steps_total = step + (unplanned ? 1 : 0);
  if (context.plan) {
    s.task = context.plan->task;
    s.held_at_end = context.plan->held_at_end;
    s.steps_total = static_cast<int>(context.plan->steps.size());
  } else {
    s.task = lifted.size() == s.objects.size() || last_lifted < 0
                 ? reasoning::RemovalTask::clear()
                 : reasoning::RemovalTask::retrieve(last_lifted);
    for (int o : holding) {
      if (o >= 0) s.held_at_end.push_back(o);
    }
    std::sort(s.held_at_end.begin(), s.held_at_end.end());
  }
  return out;
}

}  // namespace cairn::dds
