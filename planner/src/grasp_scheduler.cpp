#include "cairn/planner/grasp_scheduler.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "cairn/core/error.h"
#include "cairn/core/random.h"
#include "cairn/planner/collision_scene.h"
#include "cairn/planner/pose_path.h"

namespace cairn::planner {
namespace {

using Clock = std::chrono::steady_clock;

// Candidate order: metres of straight-line distance per metre a grasp sits off the middle.
constexpr double kRaiseWeight = 2.0;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string idList(const std::vector<int>& ids) {
  std::string s = "{";
  for (size_t i = 0; i < ids.size(); ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
  return s + "}";
}

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

int failureRank(PlanningFailure f) {
  switch (f) {
    case PlanningFailure::kNone:
      return 0;
    case PlanningFailure::kUnreachable:
      return 1;
    case PlanningFailure::kNoCollisionFreeGrasp:
      return 2;
    case PlanningFailure::kTimeBudget:
      return 3;
  }
  return 0;
}

// Where a hand is and what it holds.
struct HandState {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  int holding = -1;      // braced object, or -1
  GraspCandidate brace;  // valid while holding >= 0
};

// The result of planning one or more actions.
struct Outcome {
  bool ok = false;
  PlanningFailure failure = PlanningFailure::kNone;
  std::string reason;
  GraspActionKind attempted = GraspActionKind::kGrasp;
  Hand hand = Hand::kLeft;
  int object = -1;
  std::vector<GraspAction> actions;
  GraspCandidate candidate;  // the brace taken (planBrace)
  double length = 0.0;
};

// Tallies why candidates were rejected, for the failure reason.
class Rejections {
 public:
  void add(const std::string& why) { ++counts_[why]; }
  std::string summary() const {
    std::vector<std::pair<int, std::string>> v;
    for (const auto& [why, n] : counts_) v.push_back({-n, why});
    std::sort(v.begin(), v.end());
    std::string s;
    for (size_t i = 0; i < v.size() && i < 4; ++i) {
      s += (i ? "; " : "") + v[i].second + " (" + std::to_string(-v[i].first) + "x)";
    }
    return s;
  }

 private:
  std::map<std::string, int> counts_;
};

// The "hits the object 3" part of a validity message, without positions.
std::string hitOf(const std::string& why) {
  const auto p = why.find("hits the ");
  if (p != std::string::npos) return why.substr(p);
  const auto w = why.find("outside");
  if (w != std::string::npos) return why.substr(w);
  return why;
}

class Scheduler {
 public:
  Scheduler(const PlanningScene& scene, const RemovalPlan& plan,
            const GraspSchedulerOptions& options, GraspSchedulerStats* stats)
      : scene_(scene),
        plan_(plan),
        o_(options),
        stats_(stats ? stats : &local_stats_),
        hands_(scene.table, scene.gravity, options.hands),
        world_(scene, hands_),
        motion_(world_, options.motion) {
    for (int h = 0; h < kHandCount; ++h) {
      state_[h].pose = hands_.homePose(static_cast<Hand>(h));
      world_.placeHandObstacle(static_cast<Hand>(h), state_[h].pose, gripper().max_opening);
    }
  }

  GraspSchedule run() {
    const auto t0 = Clock::now();
    GraspSchedule out;
    out.source = scene_.source;
    out.X_CR = hands_.X_CR();
    out.seed = o_.seed;
    out.planner = o_.motion.planner;
    out.objects = scene_.objectIds();
    out.task = plan_.task;
    out.steps_total = static_cast<int>(plan_.steps.size());
    out.held_at_end = plan_.held_at_end;
    out.complete = true;
    for (size_t k = 0; k < plan_.steps.size() && out.complete; ++k) {
      const RemovalStep& step = plan_.steps[k];
      const double expected = std::clamp(1.0 - step.risk, 0.0, 1.0);
      Outcome done = planStep(static_cast<int>(k), step, expected);
      if (!done.ok) {
        out.actions.push_back(failureAction(static_cast<int>(k), done, expected));
        out.complete = false;
        break;
      }
      for (GraspAction& a : done.actions) out.actions.push_back(std::move(a));
      ++out.steps_planned;
      // Releases: braces the next step does not keep (after the last step: not held at end).
      const RemovalStep* next = k + 1 < plan_.steps.size() ? &plan_.steps[k + 1] : nullptr;
      for (int h = 0; h < kHandCount; ++h) {
        const int held = state_[h].holding;
        if (held < 0) continue;
        const bool keep = next ? (contains(next->brace, held) || next->remove == held)
                               : contains(plan_.held_at_end, held);
        if (keep) continue;
        Outcome rel = planRelease(static_cast<Hand>(h), static_cast<int>(k), expected);
        if (!rel.ok) {
          out.actions.push_back(failureAction(static_cast<int>(k), rel, expected));
          out.complete = false;
          break;
        }
        for (GraspAction& a : rel.actions) out.actions.push_back(std::move(a));
        setHome(static_cast<Hand>(h));
      }
    }
    out.planning_time = secondsSince(t0);
    return out;
  }

 private:
  const GripperGeometry& gripper() const { return hands_.gripper(); }

  HandQuery query(Hand hand, double opening, int target) const {
    HandQuery q;
    q.hand = hand;
    q.opening = opening;
    q.target_id = target;
    return q;
  }

  PlannedPath planPath(const HandQuery& q, const Eigen::Isometry3d& from,
                       const Eigen::Isometry3d& to) {
    const std::uint64_t seed = splitSeed(o_.seed, query_count_++);
    ++stats_->ompl_queries;
    PlannedPath p = motion_.plan(q, from, to, seed);
    if (!p.found()) ++stats_->ompl_failures;
    if (p.direct) ++stats_->direct_paths;
    return p;
  }

  void setHome(Hand h) {
    HandState& s = state_[static_cast<int>(h)];
    s.pose = hands_.homePose(h);
    s.holding = -1;
    world_.placeHandObstacle(h, s.pose, gripper().max_opening);
  }

  GraspAction failureAction(int step, const Outcome& o, double expected) const {
    GraspAction a;
    a.step = step;
    a.hand = o.hand;
    a.kind = o.attempted;
    a.object_id = o.object;
    a.grasp = o.attempted == GraspActionKind::kBrace || o.attempted == GraspActionKind::kRelease
                  ? GraspKind::kBrace
                  : GraspKind::kTop;
    a.planned = false;
    a.failure =
        o.failure == PlanningFailure::kNone ? PlanningFailure::kNoCollisionFreeGrasp : o.failure;
    a.reason = o.reason;
    a.pose = state_[static_cast<int>(o.hand)].pose;
    a.expected_success = expected;
    return a;
  }

  // Turns each candidate to its roll nearest to `start`; returns the indices ordered by the
  // straight-line distance from `start` to the pre-grasp pose.
  std::vector<size_t> order(std::vector<GraspCandidate>& c, const Eigen::Isometry3d& start) const {
    for (GraspCandidate& g : c) g = g.nearestRoll(start);
    std::vector<double> key(c.size());
    for (size_t i = 0; i < c.size(); ++i) {
      key[i] =
          poseDisplacement(start, c[i].preGraspPose(), hands_.radius()) + kRaiseWeight * c[i].raise;
    }
    std::vector<size_t> idx(c.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return key[a] < key[b]; });
    return idx;
  }

  // First workspace problem of the poses, or empty.
  std::string workspaceProblem(Hand h, std::initializer_list<Eigen::Isometry3d> poses) const {
    for (const Eigen::Isometry3d& X : poses) {
      const std::string p = hands_.workspaceProblem(h, X);
      if (!p.empty()) return p;
    }
    return {};
  }

  Outcome failed(Hand h, int object, GraspActionKind kind, PlanningFailure f,
                 const std::string& reason) const {
    Outcome o;
    o.hand = h;
    o.object = object;
    o.attempted = kind;
    o.failure = f;
    o.reason = reason;
    return o;
  }

  // Failure of a candidate search from its counters.
  Outcome searchFailure(Hand h, int object, GraspActionKind kind, size_t candidates, int reachable,
                        int collision_free, const std::string& first_ws,
                        const Rejections& rejections, const std::string& last_path) const {
    const std::string who = std::string(toString(kind)) + " of object " + std::to_string(object) +
                            " by the " + toString(h) + " hand: ";
    if (candidates == 0 && kind == GraspActionKind::kBrace) {
      return failed(h, object, kind, PlanningFailure::kNoCollisionFreeGrasp,
                    who + "no brace candidate: no side face of its " +
                        toString(scene_.objects[scene_.indexOf(object)].primitive.type()) +
                        " is within 30 deg of vertical with room above the table for the flat "
                        "of the hand");
    }
    if (candidates == 0) {
      // Say which limit it is: the object's narrowest grip against the opening, or the rest.
      const Primitive& p = scene_.objects[scene_.indexOf(object)].primitive;
      const double narrowest =
          p.box() ? p.box()->size.minCoeff()
                  : 2.0 * (p.cylinder() ? p.cylinder()->radius : p.sphere()->radius);
      const double grip = narrowest + 2.0 * o_.candidates.finger_clearance;
      std::ostringstream m;
      m << std::setprecision(3) << "no candidate fits the gripper: ";
      if (grip > gripper().max_opening) {
        m << "the object is " << narrowest << " m across at its narrowest, " << grip
          << " m with the finger clearance, and the gripper opens up to " << gripper().max_opening
          << " m";
      } else {
        m << "every grip of its " << toString(p.type())
          << " approaches from below or leaves the fingers too little depth above the table";
      }
      return failed(h, object, kind, PlanningFailure::kNoCollisionFreeGrasp, who + m.str());
    }
    if (reachable == 0) {
      return failed(h, object, kind, PlanningFailure::kUnreachable,
                    who + "none of the " + std::to_string(candidates) +
                        " candidates lies in the hand's workspace (first: " + first_ws + ")");
    }
    if (collision_free == 0) {
      return failed(h, object, kind, PlanningFailure::kNoCollisionFreeGrasp,
                    who + "all " + std::to_string(reachable) +
                        " reachable candidates collide: " + rejections.summary());
    }
    return failed(h, object, kind, PlanningFailure::kTimeBudget,
                  who + std::to_string(collision_free) +
                      " collision-free candidates, but no path within the planning budget (" +
                      last_path + ")");
  }

  GraspAction action(int step, Hand h, GraspActionKind kind, const GraspCandidate& c,
                     double expected) const {
    GraspAction a;
    a.step = step;
    a.hand = h;
    a.kind = kind;
    a.object_id = c.object_id;
    a.grasp = c.kind;
    a.pose = c.X_CH;
    a.opening = c.opening;
    a.expected_success = expected;
    return a;
  }

  Outcome planBrace(Hand h, int object, int step, double expected) {
    const auto t0 = Clock::now();
    const PlanningObject& obj = scene_.objects[scene_.indexOf(object)];
    std::vector<GraspCandidate> cands = braceCandidates(obj, hands_, o_.candidates);
    const Eigen::Isometry3d start = state_[static_cast<int>(h)].pose;
    int reachable = 0, collision_free = 0, planned = 0;
    std::string first_ws, last_path = "no candidate reached OMPL";
    Rejections rejections;
    for (size_t i : order(cands, start)) {
      const GraspCandidate& c = cands[i];
      ++stats_->candidates_considered;
      const Eigen::Isometry3d pre = c.preGraspPose();
      const std::string ws = workspaceProblem(h, {c.X_CH, pre});
      if (!ws.empty()) {
        ++stats_->candidates_rejected_workspace;
        if (first_ws.empty()) first_ws = ws;
        continue;
      }
      ++reachable;
      const HandQuery q = query(h, gripper().max_opening, object);
      std::string why;
      if (!motion_.poseValid(q, c.X_CH, &why)) {
        rejections.add("brace pose " + hitOf(why));
      } else if (!motion_.poseValid(q, pre, &why)) {
        rejections.add("pre-brace pose " + hitOf(why));
      } else if (!motion_.straightMotionValid(q, pre, c.X_CH, &why)) {
        rejections.add("approach " + hitOf(why));
      } else {
        ++collision_free;
        if (planned >= o_.max_planned_candidates) break;
        ++planned;
        const PlannedPath path = planPath(q, start, pre);
        if (!path.found()) {
          last_path = path.message;
          continue;
        }
        Outcome out;
        out.ok = true;
        out.hand = h;
        out.object = object;
        out.candidate = c;
        GraspAction a = action(step, h, GraspActionKind::kBrace, c, expected);
        a.path = path.waypoints;
        a.path.push_back(c.X_CH);
        a.path_length = pathLength(a.path, hands_.radius());
        a.planning_time = secondsSince(t0);
        out.length = a.path_length;
        out.actions.push_back(std::move(a));
        return out;
      }
      ++stats_->candidates_rejected_collision;
    }
    return searchFailure(h, object, GraspActionKind::kBrace, cands.size(), reachable,
                         collision_free, first_ws, rejections, last_path);
  }

  Outcome planPick(Hand h, int object, int step, double expected) {
    auto t0 = Clock::now();
    const int index = scene_.indexOf(object);
    const PlanningObject& obj = scene_.objects[index];
    std::vector<GraspCandidate> cands = graspCandidates(obj, hands_, o_.candidates);
    const HandState& hs = state_[static_cast<int>(h)];

    // A hand bracing this object backs off to its pre-brace pose first.
    Eigen::Isometry3d start = hs.pose;
    std::vector<Eigen::Isometry3d> prefix;
    if (hs.holding == object) {
      const Eigen::Isometry3d pre = hs.brace.preGraspPose();
      std::string why;
      if (!motion_.straightMotionValid(query(h, gripper().max_opening, object), hs.pose, pre,
                                       &why)) {
        return failed(h, object, GraspActionKind::kGrasp, PlanningFailure::kNoCollisionFreeGrasp,
                      "grasp of object " + std::to_string(object) + " by the " + toString(h) +
                          " hand: cannot back off from its brace: " + why);
      }
      prefix.push_back(hs.pose);
      start = pre;
    }

    const Eigen::Vector3d lift = o_.lift_height * hands_.up_C();
    const Eigen::Isometry3d home = hands_.homePose(h);
    int reachable = 0, collision_free = 0, planned = 0;
    std::string first_ws, last_path = "no candidate reached OMPL";
    Rejections rejections;
    for (size_t i : order(cands, start)) {
      const GraspCandidate& c = cands[i];
      ++stats_->candidates_considered;
      const Eigen::Isometry3d pre = c.preGraspPose();
      Eigen::Isometry3d lifted = c.X_CH;
      lifted.translation() += lift;
      const std::string ws = workspaceProblem(h, {c.X_CH, pre, lifted});
      if (!ws.empty()) {
        ++stats_->candidates_rejected_workspace;
        if (first_ws.empty()) first_ws = ws;
        continue;
      }
      ++reachable;
      const HandQuery qa = query(h, c.opening, object);
      HandQuery ql = query(h, c.opening, -1);
      ql.carried =
          CarriedObject{object, obj.primitive.transformed(c.X_CH.inverse()), o_.carried_shrink};
      std::string why;
      bool ok = false;
      if (!motion_.poseValid(qa, c.X_CH, &why)) {
        rejections.add("grasp pose " + hitOf(why));
      } else if (!motion_.poseValid(qa, pre, &why)) {
        rejections.add("pre-grasp pose " + hitOf(why));
      } else if (!motion_.straightMotionValid(qa, pre, c.X_CH, &why)) {
        rejections.add("approach " + hitOf(why));
      } else {
        world_.setObjectPresent(object, false);
        ok = motion_.straightMotionValid(ql, c.X_CH, lifted, &why);
        world_.setObjectPresent(object, true);
        if (!ok) rejections.add("lift " + hitOf(why));
      }
      if (!ok) {
        ++stats_->candidates_rejected_collision;
        continue;
      }
      ++collision_free;
      if (planned >= o_.max_planned_candidates) break;
      ++planned;
      const PlannedPath approach = planPath(qa, start, pre);
      if (!approach.found()) {
        last_path = approach.message;
        continue;
      }
      const double grasp_time = secondsSince(t0);
      const auto t1 = Clock::now();
      world_.setObjectPresent(object, false);
      const PlannedPath retreat = planPath(ql, lifted, home);
      world_.setObjectPresent(object, true);
      if (!retreat.found()) {
        last_path = "retreat: " + retreat.message;
        continue;
      }
      Outcome out;
      out.ok = true;
      out.hand = h;
      out.object = object;
      GraspAction g = action(step, h, GraspActionKind::kGrasp, c, expected);
      g.path = prefix;
      g.path.insert(g.path.end(), approach.waypoints.begin(), approach.waypoints.end());
      g.path.push_back(c.X_CH);
      g.path_length = pathLength(g.path, hands_.radius());
      g.planning_time = grasp_time;
      GraspAction l = action(step, h, GraspActionKind::kLift, c, expected);
      l.path = {c.X_CH};
      l.path.insert(l.path.end(), retreat.waypoints.begin(), retreat.waypoints.end());
      l.path_length = pathLength(l.path, hands_.radius());
      l.planning_time = secondsSince(t1);
      out.length = g.path_length + l.path_length;
      out.actions.push_back(std::move(g));
      out.actions.push_back(std::move(l));
      return out;
    }
    return searchFailure(h, object, GraspActionKind::kGrasp, cands.size(), reachable,
                         collision_free, first_ws, rejections, last_path);
  }

  Outcome planRelease(Hand h, int step, double expected) {
    const auto t0 = Clock::now();
    const HandState& hs = state_[static_cast<int>(h)];
    const int object = hs.holding;
    const HandQuery q = query(h, gripper().max_opening, object);
    const Eigen::Isometry3d pre = hs.brace.preGraspPose();
    const std::string who =
        "release of object " + std::to_string(object) + " by the " + toString(h) + " hand: ";
    std::string why;
    if (!motion_.straightMotionValid(q, hs.pose, pre, &why)) {
      return failed(h, object, GraspActionKind::kRelease, PlanningFailure::kNoCollisionFreeGrasp,
                    who + "cannot back off: " + why);
    }
    const PlannedPath path = planPath(q, pre, hands_.homePose(h));
    if (!path.found()) {
      return failed(h, object, GraspActionKind::kRelease, PlanningFailure::kTimeBudget,
                    who + path.message);
    }
    Outcome out;
    out.ok = true;
    out.hand = h;
    out.object = object;
    GraspAction a = action(step, h, GraspActionKind::kRelease, hs.brace, expected);
    a.path = {hs.pose};
    a.path.insert(a.path.end(), path.waypoints.begin(), path.waypoints.end());
    a.path_length = pathLength(a.path, hands_.radius());
    a.planning_time = secondsSince(t0);
    out.length = a.path_length;
    out.actions.push_back(std::move(a));
    return out;
  }

  Outcome planStep(int k, const RemovalStep& step, double expected) {
    if (scene_.indexOf(step.remove) < 0) {
      return failed(
          Hand::kLeft, step.remove, GraspActionKind::kGrasp, PlanningFailure::kNoCollisionFreeGrasp,
          "object " + std::to_string(step.remove) + " has no fitted primitive: nothing to grasp");
    }
    int holder = -1;
    for (int h = 0; h < kHandCount; ++h) {
      if (state_[h].holding == step.remove) holder = h;
    }
    std::vector<int> new_braces;
    for (int b : step.brace) {
      bool held = false;
      for (int h = 0; h < kHandCount; ++h) held = held || state_[h].holding == b;
      if (!held) new_braces.push_back(b);
    }
    for (int b : new_braces) {
      if (scene_.indexOf(b) < 0) {
        return failed(Hand::kLeft, b, GraspActionKind::kBrace,
                      PlanningFailure::kNoCollisionFreeGrasp,
                      "object " + std::to_string(b) + " has no fitted primitive: nothing to brace");
      }
    }

    Outcome best, worst_failure;
    bool have_best = false, have_failure = false;
    for (int p = 0; p < kHandCount; ++p) {
      if (holder >= 0 && p != holder) continue;
      if (holder < 0 && state_[p].holding >= 0) continue;
      const Hand picker = static_cast<Hand>(p);
      const Hand bracer = otherHand(picker);
      if (!new_braces.empty() && state_[static_cast<int>(bracer)].holding >= 0) continue;

      Outcome attempt;
      attempt.ok = true;
      if (!new_braces.empty()) {
        Outcome brace = planBrace(bracer, new_braces.front(), k, expected);
        if (!brace.ok) {
          attempt = brace;
        } else {
          world_.placeHandObstacle(bracer, brace.candidate.X_CH, brace.candidate.opening);
          Outcome pick = planPick(picker, step.remove, k, expected);
          const HandState& bs = state_[static_cast<int>(bracer)];
          world_.placeHandObstacle(bracer, bs.pose,
                                   bs.holding >= 0 ? bs.brace.opening : gripper().max_opening);
          if (!pick.ok) {
            attempt = pick;
          } else {
            attempt = brace;
            attempt.length += pick.length;
            for (GraspAction& a : pick.actions) attempt.actions.push_back(std::move(a));
          }
        }
      } else {
        attempt = planPick(picker, step.remove, k, expected);
      }
      if (attempt.ok) {
        if (!have_best || attempt.length < best.length) {
          best = std::move(attempt);
          have_best = true;
        }
      } else if (!have_failure ||
                 failureRank(attempt.failure) > failureRank(worst_failure.failure)) {
        worst_failure = std::move(attempt);
        have_failure = true;
      }
    }
    if (!have_best) {
      if (!have_failure) throw std::logic_error("grasp scheduler: no hand assignment to try");
      return worst_failure;
    }

    // Commit: the brace stays, the picking hand is home, the object is gone.
    for (const GraspAction& a : best.actions) {
      if (a.kind == GraspActionKind::kBrace) {
        HandState& s = state_[static_cast<int>(a.hand)];
        s.holding = a.object_id;
        s.pose = a.pose;
        s.brace = best.candidate;
        world_.placeHandObstacle(a.hand, a.pose, a.opening);
      }
      if (a.kind == GraspActionKind::kLift) setHome(a.hand);
    }
    world_.setObjectPresent(step.remove, false);
    return best;
  }

  const PlanningScene& scene_;
  const RemovalPlan& plan_;
  const GraspSchedulerOptions& o_;
  GraspSchedulerStats local_stats_;
  GraspSchedulerStats* stats_;
  HandModel hands_;
  CollisionScene world_;
  MotionPlanner motion_;
  std::array<HandState, kHandCount> state_;
  std::uint64_t query_count_ = 1;
};

void validatePlan(const PlanningScene& scene, const RemovalPlan& plan) {
  throwInputErrorUnless(!plan.steps.empty(), "removal plan has no steps: nothing to schedule");
  std::vector<int> known = scene.objectIds();
  known.insert(known.end(), scene.unmodelled.begin(), scene.unmodelled.end());
  std::sort(known.begin(), known.end());
  const std::string where = scene.source.empty() ? "the scene" : "scene " + scene.source;
  if (!plan.objects.empty()) {
    std::vector<int> planned = plan.objects;
    std::sort(planned.begin(), planned.end());
    throwInputErrorUnless(planned == known, "removal plan was made for objects " + idList(planned) +
                                                " but " + where + " has " + idList(known) +
                                                " (a plan of another scene?)");
  }
  std::vector<int> removed;
  for (size_t k = 0; k < plan.steps.size(); ++k) {
    const RemovalStep& s = plan.steps[k];
    const std::string step = "removal plan step " + std::to_string(k) + ": ";
    throwInputErrorUnless(std::binary_search(known.begin(), known.end(), s.remove),
                          step + "object " + std::to_string(s.remove) + " is not in " + where +
                              " (unknown object; a plan of another scene?)");
    throwInputErrorUnless(!contains(removed, s.remove),
                          step + "object " + std::to_string(s.remove) + " is removed twice");
    throwInputErrorUnless(s.brace.size() <= 1,
                          step + "braces " + std::to_string(s.brace.size()) +
                              " objects; the two-handed robot can brace one while it picks");
    for (int b : s.brace) {
      throwInputErrorUnless(std::binary_search(known.begin(), known.end(), b),
                            step + "braced object " + std::to_string(b) + " is not in " + where +
                                " (unknown object; a plan of another scene?)");
      throwInputErrorUnless(b != s.remove,
                            step + "braces the object it removes (" + std::to_string(b) + ")");
      throwInputErrorUnless(!contains(removed, b), step + "braces object " + std::to_string(b) +
                                                       ", removed in an earlier step");
    }
    removed.push_back(s.remove);
  }
  for (int h : plan.held_at_end) {
    throwInputErrorUnless(std::binary_search(known.begin(), known.end(), h),
                          "removal plan: held_at_end names object " + std::to_string(h) +
                              ", which is not in " + where);
  }
}

}  // namespace

bool GraspSchedulerOptions::isValid(std::string* why) const {
  if (!hands.isValid(why)) return false;
  if (!candidates.isValid(why)) return false;
  if (!motion.isValid(why)) return false;
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!std::isfinite(carried_shrink) || carried_shrink < 0.0) {
    return fail("carried_shrink must be finite and >= 0");
  }
  if (!std::isfinite(lift_height) || lift_height <= 0.0) {
    return fail("lift_height must be finite and > 0");
  }
  if (max_planned_candidates < 1) return fail("max_planned_candidates must be >= 1");
  return true;
}

GraspSchedule scheduleGrasps(const PlanningScene& scene, const RemovalPlan& plan,
                             const GraspSchedulerOptions& options, GraspSchedulerStats* stats) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("grasp scheduler options: " + why);
  const std::string problem = scene.problem();
  throwInputErrorUnless(problem.empty(), problem);
  validatePlan(scene, plan);
  Scheduler scheduler(scene, plan, options, stats);
  return scheduler.run();
}

}  // namespace cairn::planner
