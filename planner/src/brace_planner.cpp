#include "brace_planner.h"

#include "cairn/planner/pose_path.h"

namespace cairn::planner::detail {

Outcome planBrace(ScheduleContext& ctx, Hand h, int object, int step, double expected) {
  const auto t0 = Clock::now();
  const PlanningScene& scene = ctx.scene();
  GraspSchedulerStats& stats = ctx.stats();
  MotionPlanner& motion = ctx.motion();
  const PlanningObject& obj = scene.objects[scene.indexOf(object)];
  std::vector<GraspCandidate> cands = braceCandidates(obj, ctx.hands(), ctx.options().candidates);
  const Eigen::Isometry3d start = ctx.state(h).pose;
  CandidateSearch search;
  for (size_t i : ctx.order(cands, start)) {
    const GraspCandidate& c = cands[i];
    const Eigen::Isometry3d pre = c.preGraspPose();
    if (!ctx.reachable(h, {c.X_CH, pre}, &search)) continue;
    const HandQuery q = ctx.query(h, ctx.gripper().max_opening, object);
    std::string why;
    if (!motion.poseValid(q, c.X_CH, &why)) {
      search.rejections.add("brace pose " + hitOf(why));
    } else if (!motion.poseValid(q, pre, &why)) {
      search.rejections.add("pre-brace pose " + hitOf(why));
    } else if (!motion.straightMotionValid(q, pre, c.X_CH, &why)) {
      search.rejections.add("approach " + hitOf(why));
    } else {
      ++search.collision_free;
      if (search.planned >= ctx.options().max_planned_candidates) break;
      ++search.planned;
      const PlannedPath path = ctx.planPath(q, start, pre);
      if (!path.found()) {
        search.last_path = path.message;
        continue;
      }
      Outcome out;
      out.ok = true;
      out.hand = h;
      out.object = object;
      out.candidate = c;
      GraspAction a = ctx.action(step, h, GraspActionKind::kBrace, c, expected);
      a.path = path.waypoints;
      a.path.push_back(c.X_CH);
      a.path_length = pathLength(a.path, ctx.hands().radius());
      a.planning_time = secondsSince(t0);
      out.length = a.path_length;
      out.actions.push_back(std::move(a));
      return out;
    }
    ++stats.candidates_rejected_collision;
  }
  return ctx.searchFailure(h, object, GraspActionKind::kBrace, cands.size(), search);
}

Outcome planRelease(ScheduleContext& ctx, Hand h, int step, double expected) {
  const auto t0 = Clock::now();
  const HandState& hs = ctx.state(h);
  const int object = hs.holding;
  const HandQuery q = ctx.query(h, ctx.gripper().max_opening, object);
  const Eigen::Isometry3d pre = hs.brace.preGraspPose();
  const std::string who =
      "release of object " + std::to_string(object) + " by the " + toString(h) + " hand: ";
  std::string why;
  if (!ctx.motion().straightMotionValid(q, hs.pose, pre, &why)) {
    return ctx.failed(h, object, GraspActionKind::kRelease,
                      PlanningFailure::kNoCollisionFreeGrasp, who + "cannot back off: " + why);
  }
  const PlannedPath path = ctx.planPath(q, pre, ctx.hands().homePose(h));
  if (!path.found()) {
    return ctx.failed(h, object, GraspActionKind::kRelease, PlanningFailure::kTimeBudget,
                      who + path.message);
  }
  Outcome out;
  out.ok = true;
  out.hand = h;
  out.object = object;
  GraspAction a = ctx.action(step, h, GraspActionKind::kRelease, hs.brace, expected);
  a.path = {hs.pose};
  a.path.insert(a.path.end(), path.waypoints.begin(), path.waypoints.end());
  a.path_length = pathLength(a.path, ctx.hands().radius());
  a.planning_time = secondsSince(t0);
  out.length = a.path_length;
  out.actions.push_back(std::move(a));
  return out;
}

}  // namespace cairn::planner::detail
