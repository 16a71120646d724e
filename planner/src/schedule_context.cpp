#include "schedule_context.h"

#include <algorithm>
#include <iomanip>
#include <numeric>
#include <sstream>

#include "cairn/core/random.h"
#include "cairn/planner/pose_path.h"

namespace cairn::planner::detail {
namespace {

// Candidate order: metres of straight-line distance per metre a grasp sits off the middle.
constexpr double kRaiseWeight = 2.0;

}  // namespace

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string Rejections::summary() const {
  std::vector<std::pair<int, std::string>> v;
  for (const auto& [why, n] : counts_) v.push_back({-n, why});
  std::sort(v.begin(), v.end());
  std::string s;
  for (size_t i = 0; i < v.size() && i < 4; ++i) {
    s += (i ? "; " : "") + v[i].second + " (" + std::to_string(-v[i].first) + "x)";
  }
  return s;
}

std::string hitOf(const std::string& why) {
  const auto p = why.find("hits the ");
  if (p != std::string::npos) return why.substr(p);
  const auto w = why.find("outside");
  if (w != std::string::npos) return why.substr(w);
  return why;
}

ScheduleContext::ScheduleContext(const PlanningScene& scene, const GraspSchedulerOptions& options,
                                 GraspSchedulerStats* stats)
    : scene_(scene),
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

HandQuery ScheduleContext::query(Hand hand, double opening, int target) const {
  HandQuery q;
  q.hand = hand;
  q.opening = opening;
  q.target_id = target;
  return q;
}

PlannedPath ScheduleContext::planPath(const HandQuery& q, const Eigen::Isometry3d& from,
                                      const Eigen::Isometry3d& to) {
  const std::uint64_t seed = splitSeed(o_.seed, query_count_++);
  ++stats_->ompl_queries;
  PlannedPath p = motion_.plan(q, from, to, seed);
  if (!p.found()) ++stats_->ompl_failures;
  if (p.direct) ++stats_->direct_paths;
  return p;
}

void ScheduleContext::setHome(Hand h) {
  HandState& s = state(h);
  s.pose = hands_.homePose(h);
  s.holding = -1;
  world_.placeHandObstacle(h, s.pose, gripper().max_opening);
}

std::vector<size_t> ScheduleContext::order(std::vector<GraspCandidate>& c,
                                           const Eigen::Isometry3d& start) const {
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

bool ScheduleContext::reachable(Hand h, std::initializer_list<Eigen::Isometry3d> poses,
                                CandidateSearch* search) {
  ++stats_->candidates_considered;
  for (const Eigen::Isometry3d& X : poses) {
    const std::string p = hands_.workspaceProblem(h, X);
    if (!p.empty()) {
      ++stats_->candidates_rejected_workspace;
      if (search->first_ws.empty()) search->first_ws = p;
      return false;
    }
  }
  ++search->reachable;
  return true;
}

Outcome ScheduleContext::failed(Hand h, int object, GraspActionKind kind, PlanningFailure f,
                                const std::string& reason) const {
  Outcome o;
  o.hand = h;
  o.object = object;
  o.attempted = kind;
  o.failure = f;
  o.reason = reason;
  return o;
}

Outcome ScheduleContext::searchFailure(Hand h, int object, GraspActionKind kind,
                                       size_t candidates, const CandidateSearch& search) const {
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
  if (search.reachable == 0) {
    return failed(h, object, kind, PlanningFailure::kUnreachable,
                  who + "none of the " + std::to_string(candidates) +
                      " candidates lies in the hand's workspace (first: " + search.first_ws +
                      ")");
  }
  if (search.collision_free == 0) {
    return failed(h, object, kind, PlanningFailure::kNoCollisionFreeGrasp,
                  who + "all " + std::to_string(search.reachable) +
                      " reachable candidates collide: " + search.rejections.summary());
  }
  return failed(h, object, kind, PlanningFailure::kTimeBudget,
                who + std::to_string(search.collision_free) +
                    " collision-free candidates, but no path within the planning budget (" +
                    search.last_path + ")");
}

GraspAction ScheduleContext::action(int step, Hand h, GraspActionKind kind,
                                    const GraspCandidate& c, double expected) const {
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

}  // namespace cairn::planner::detail
