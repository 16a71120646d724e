#include "cairn/planner/grasp_schedule.h"

#include <cmath>

#include "cairn/core/error.h"
#include "cairn/core/json.h"
#include "cairn/core/json_read.h"
#include "cairn/core/limits.h"

namespace cairn::planner {
namespace {

using nlohmann::json;

const json& field(const json& j, const char* name, const std::string& what) {
  throwInputErrorUnless(j.is_object(), what + " is not a JSON object");
  auto it = j.find(name);
  throwInputErrorUnless(it != j.end(), what + " has no field \"" + name + "\"");
  return *it;
}

double number(const json& j, const std::string& what) {
  throwInputErrorUnless(j.is_number(), what + " is not a number");
  const double v = j.get<double>();
  throwInputErrorUnless(std::isfinite(v), what + " is not finite");
  return v;
}

double nonNegative(const json& j, const std::string& what) {
  const double v = number(j, what);
  throwInputErrorUnless(v >= 0.0, what + " is negative");
  return v;
}

/// A count or step index in [0, limits::kMaxSteps], read without narrowing.
int stepCount(const json& j, const std::string& what) {
  return static_cast<int>(
      jsonInteger(j, what, 0, static_cast<std::int64_t>(limits::kMaxSteps)));
}

bool boolean(const json& j, const std::string& what) {
  throwInputErrorUnless(j.is_boolean(), what + " is not true or false");
  return j.get<bool>();
}

std::string text(const json& j, const std::string& what) {
  throwInputErrorUnless(j.is_string(), what + " is not a string");
  return j.get<std::string>();
}

std::vector<int> ids(const json& j, const std::string& what) {
  throwInputErrorUnless(j.is_array(), what + " is not an array of object ids");
  requireJsonSizeAtMost(j, limits::kMaxObjects, "kMaxObjects", what);
  std::vector<int> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    out.push_back(jsonObjectId(j[i], what + "[" + std::to_string(i) + "]"));
  }
  return out;
}

template <typename Enum, int N>
Enum enumFromString(const json& j, const std::string& what, const Enum (&values)[N]) {
  const std::string s = text(j, what);
  for (Enum v : values) {
    if (s == toString(v)) return v;
  }
  std::string known;
  for (Enum v : values) known += std::string(known.empty() ? "" : ", ") + "\"" + toString(v) + "\"";
  throw InputError(what + ": unknown value \"" + s + "\" (known: " + known + ")");
}

constexpr Hand kHands[] = {Hand::kLeft, Hand::kRight};
constexpr GraspActionKind kKinds[] = {GraspActionKind::kBrace, GraspActionKind::kGrasp,
                                      GraspActionKind::kLift, GraspActionKind::kRelease};
constexpr GraspKind kGraspKinds[] = {GraspKind::kTop, GraspKind::kSide, GraspKind::kBrace};
constexpr PlanningFailure kFailures[] = {PlanningFailure::kNone, PlanningFailure::kUnreachable,
                                         PlanningFailure::kNoCollisionFreeGrasp,
                                         PlanningFailure::kTimeBudget};

}  // namespace

const char* toString(GraspActionKind kind) {
  switch (kind) {
    case GraspActionKind::kBrace:
      return "brace";
    case GraspActionKind::kGrasp:
      return "grasp";
    case GraspActionKind::kLift:
      return "lift";
    case GraspActionKind::kRelease:
      return "release";
  }
  return "unknown";
}

const char* toString(PlanningFailure failure) {
  switch (failure) {
    case PlanningFailure::kNone:
      return "none";
    case PlanningFailure::kUnreachable:
      return "unreachable";
    case PlanningFailure::kNoCollisionFreeGrasp:
      return "no collision-free grasp";
    case PlanningFailure::kTimeBudget:
      return "time budget";
  }
  return "unknown";
}

const GraspAction* GraspSchedule::firstFailure() const {
  for (const GraspAction& a : actions) {
    if (!a.planned) return &a;
  }
  return nullptr;
}

json poseToJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return {{"position", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quaternion", {q.w(), q.x(), q.y(), q.z()}}};
}

Eigen::Isometry3d poseFromJson(const json& j, const std::string& what) {
  const Eigen::VectorXd p = vectorFromJson(field(j, "position", what), what + ".position", 3);
  const Eigen::VectorXd q = vectorFromJson(field(j, "quaternion", what), what + ".quaternion", 4);
  throwInputErrorUnless(q.norm() > 1e-9, what + ".quaternion has zero norm");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = p;
  return X;
}

json toJson(const GraspSchedule& s) {
  json actions = json::array();
  for (const GraspAction& a : s.actions) {
    json path = json::array();
    for (const Eigen::Isometry3d& X : a.path) path.push_back(poseToJson(X));
    actions.push_back({{"step", a.step},
                       {"hand", toString(a.hand)},
                       {"action", toString(a.kind)},
                       {"object", a.object_id},
                       {"grasp", toString(a.grasp)},
                       {"planned", a.planned},
                       {"failure", toString(a.failure)},
                       {"reason", a.reason},
                       {"pose", poseToJson(a.pose)},
                       {"opening", a.opening},
                       {"path", path},
                       {"path_length", a.path_length},
                       {"planning_time", a.planning_time},
                       {"expected_success", a.expected_success}});
  }
  json task = {{"kind", toString(s.task.kind)}};
  if (s.task.kind == reasoning::RemovalTask::Kind::kRetrieve) task["target"] = s.task.target;
  return {{"format", GraspSchedule::kFormat},
          {"source", s.source},
          {"frame", "C"},
          {"X_CR", poseToJson(s.X_CR)},
          {"seed", s.seed},
          {"planner", s.planner},
          {"objects", s.objects},
          {"task", task},
          {"actions", actions},
          {"complete", s.complete},
          {"steps_planned", s.steps_planned},
          {"steps_total", s.steps_total},
          {"held_at_end", s.held_at_end},
          {"planning_time", s.planning_time}};
}

GraspSchedule graspScheduleFromJson(const json& j) {
  const std::string what = "grasp schedule";
  const std::string format = text(field(j, "format", what), what + ".format");
  throwInputErrorUnless(
      format == GraspSchedule::kFormat,
      what + ": format is \"" + format + "\", expected \"" + GraspSchedule::kFormat + "\"");
  GraspSchedule s;
  if (j.contains("source")) s.source = text(j["source"], what + ".source");
  if (j.contains("X_CR")) s.X_CR = poseFromJson(j["X_CR"], what + ".X_CR");
  if (j.contains("seed")) {
    s.seed = jsonUnsigned(j["seed"], what + ".seed");
  }
  if (j.contains("planner")) s.planner = text(j["planner"], what + ".planner");
  if (j.contains("objects")) s.objects = ids(j["objects"], what + ".objects");
  if (j.contains("task")) {
    const json& t = j["task"];
    const std::string kind = text(field(t, "kind", what + ".task"), what + ".task.kind");
    if (kind == "clear") {
      s.task = reasoning::RemovalTask::clear();
    } else if (kind == "retrieve") {
      s.task = reasoning::RemovalTask::retrieve(
          jsonObjectId(field(t, "target", what + ".task"), what + ".task.target"));
    } else {
      throw InputError(what + ".task.kind: unknown value \"" + kind + "\"");
    }
  }
  const json& actions = field(j, "actions", what);
  throwInputErrorUnless(actions.is_array(), what + ".actions is not an array");
  requireJsonSizeAtMost(actions, limits::kMaxSteps, "kMaxSteps", what + ".actions");
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const std::string w = what + ".actions[" + std::to_string(i) + "]";
    const json& a = actions[i];
    GraspAction out;
    out.step = stepCount(field(a, "step", w), w + ".step");
    out.hand = enumFromString(field(a, "hand", w), w + ".hand", kHands);
    out.kind = enumFromString(field(a, "action", w), w + ".action", kKinds);
    out.object_id = jsonObjectId(field(a, "object", w), w + ".object");
    if (a.contains("grasp")) out.grasp = enumFromString(a["grasp"], w + ".grasp", kGraspKinds);
    out.planned = boolean(field(a, "planned", w), w + ".planned");
    if (a.contains("failure")) {
      out.failure = enumFromString(a["failure"], w + ".failure", kFailures);
    }
    throwInputErrorUnless(out.planned == (out.failure == PlanningFailure::kNone),
                          w + ": \"planned\" and \"failure\" disagree");
    if (a.contains("reason")) out.reason = text(a["reason"], w + ".reason");
    out.pose = poseFromJson(field(a, "pose", w), w + ".pose");
    if (a.contains("opening")) out.opening = nonNegative(a["opening"], w + ".opening");
    const json& path = field(a, "path", w);
    throwInputErrorUnless(path.is_array(), w + ".path is not an array");
    requireJsonSizeAtMost(path, limits::kMaxPathWaypoints, "kMaxPathWaypoints", w + ".path");
    for (std::size_t k = 0; k < path.size(); ++k) {
      out.path.push_back(poseFromJson(path[k], w + ".path[" + std::to_string(k) + "]"));
    }
    if (a.contains("path_length"))
      out.path_length = nonNegative(a["path_length"], w + ".path_length");
    if (a.contains("planning_time")) {
      out.planning_time = nonNegative(a["planning_time"], w + ".planning_time");
    }
    if (a.contains("expected_success")) {
      out.expected_success = nonNegative(a["expected_success"], w + ".expected_success");
      throwInputErrorUnless(out.expected_success <= 1.0, w + ".expected_success exceeds 1");
    }
    s.actions.push_back(std::move(out));
  }
  s.complete = boolean(field(j, "complete", what), what + ".complete");
  if (j.contains("steps_planned"))
    s.steps_planned = stepCount(j["steps_planned"], what + ".steps_planned");
  if (j.contains("steps_total")) s.steps_total = stepCount(j["steps_total"], what + ".steps_total");
  if (j.contains("held_at_end")) s.held_at_end = ids(j["held_at_end"], what + ".held_at_end");
  if (j.contains("planning_time")) {
    s.planning_time = nonNegative(j["planning_time"], what + ".planning_time");
  }
  return s;
}

}  // namespace cairn::planner
