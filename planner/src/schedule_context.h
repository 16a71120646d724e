#pragma once
/// @file
/// Internal to the grasp scheduler: the state one schedule is planned in (the hands, the
/// collision world, the motion planner, what each hand holds) and the helpers the pick and brace
/// planners share (candidate order, workspace checks, failure reasons). Frame C, metres.

#include <Eigen/Geometry>
#include <array>
#include <chrono>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <string>
#include <vector>

#include "cairn/planner/collision_scene.h"
#include "cairn/planner/grasp_candidate.h"
#include "cairn/planner/grasp_schedule.h"
#include "cairn/planner/grasp_scheduler.h"
#include "cairn/planner/hand_model.h"
#include "cairn/planner/motion_planner.h"
#include "cairn/planner/planning_scene.h"

namespace cairn::planner::detail {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0);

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
  std::string summary() const;

 private:
  std::map<std::string, int> counts_;
};

// The tallies of one candidate search (planPick, planBrace), for its failure reason.
struct CandidateSearch {
  int reachable = 0;       // candidates whose poses are all in the hand's workspace
  int collision_free = 0;  // of those, the ones whose poses and straight motions are free
  int planned = 0;         // of those, the ones handed to OMPL
  std::string first_ws;    // the first workspace problem
  std::string last_path = "no candidate reached OMPL";
  Rejections rejections;   // why the reachable ones collided
};

// The "hits the object 3" part of a validity message, without positions.
std::string hitOf(const std::string& why);

// The world of one schedule and the helpers shared by pick and brace planning. The scene, the
// options and the stats outlive it.
class ScheduleContext {
 public:
  ScheduleContext(const PlanningScene& scene, const GraspSchedulerOptions& options,
                  GraspSchedulerStats* stats);
  ScheduleContext(const ScheduleContext&) = delete;
  ScheduleContext& operator=(const ScheduleContext&) = delete;

  const PlanningScene& scene() const { return scene_; }
  const GraspSchedulerOptions& options() const { return o_; }
  GraspSchedulerStats& stats() { return *stats_; }
  const HandModel& hands() const { return hands_; }
  const GripperGeometry& gripper() const { return hands_.gripper(); }
  CollisionScene& world() { return world_; }
  MotionPlanner& motion() { return motion_; }
  HandState& state(Hand h) { return state_[static_cast<int>(h)]; }
  const HandState& state(Hand h) const { return state_[static_cast<int>(h)]; }

  HandQuery query(Hand hand, double opening, int target) const;
  // One OMPL query with the next query's seed (split from the options' seed), counted in stats.
  PlannedPath planPath(const HandQuery& q, const Eigen::Isometry3d& from,
                       const Eigen::Isometry3d& to);
  // The hand back home, holding nothing.
  void setHome(Hand h);

  // Turns each candidate to its roll nearest to `start`; returns the indices ordered by the
  // straight-line distance from `start` to the pre-grasp pose.
  std::vector<size_t> order(std::vector<GraspCandidate>& c, const Eigen::Isometry3d& start) const;
  // Counts a candidate as considered; whether all its poses are in hand h's workspace (counted
  // as reachable in *search, else as a workspace rejection with the first problem kept).
  bool reachable(Hand h, std::initializer_list<Eigen::Isometry3d> poses, CandidateSearch* search);
  Outcome failed(Hand h, int object, GraspActionKind kind, PlanningFailure f,
                 const std::string& reason) const;
  // Failure of a candidate search from its counters.
  Outcome searchFailure(Hand h, int object, GraspActionKind kind, size_t candidates,
                        const CandidateSearch& search) const;
  GraspAction action(int step, Hand h, GraspActionKind kind, const GraspCandidate& c,
                     double expected) const;

 private:
  const PlanningScene& scene_;
  const GraspSchedulerOptions& o_;
  GraspSchedulerStats local_stats_;
  GraspSchedulerStats* stats_;
  HandModel hands_;
  CollisionScene world_;
  MotionPlanner motion_;
  std::array<HandState, kHandCount> state_;
  std::uint64_t query_count_ = 1;
};

}  // namespace cairn::planner::detail
