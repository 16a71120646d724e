#include "pick_planner.h"

#include "cairn/planner/pose_path.h"

namespace cairn::planner::detail {

Outcome planPick(ScheduleContext& ctx, Hand h, int object, int step, double expected) {
  auto t0 = Clock::now();
  const PlanningScene& scene = ctx.scene();
  const GraspSchedulerOptions& o = ctx.options();
  const HandModel& hands = ctx.hands();
  GraspSchedulerStats& stats = ctx.stats();
  CollisionScene& world = ctx.world();
  MotionPlanner& motion = ctx.motion();
  const int index = scene.indexOf(object);
  const PlanningObject& obj = scene.objects[index];
  std::vector<GraspCandidate> cands = graspCandidates(obj, hands, o.candidates);
  const HandState& hs = ctx.state(h);

  // A hand bracing this object backs off to its pre-brace pose first.
  Eigen::Isometry3d start = hs.pose;
  std::vector<Eigen::Isometry3d> prefix;
  if (hs.holding == object) {
    const Eigen::Isometry3d pre = hs.brace.preGraspPose();
    std::string why;
    if (!motion.straightMotionValid(ctx.query(h, ctx.gripper().max_opening, object), hs.pose,
                                    pre, &why)) {
      return ctx.failed(h, object, GraspActionKind::kGrasp,
                        PlanningFailure::kNoCollisionFreeGrasp,
                        "grasp of object " + std::to_string(object) + " by the " + toString(h) +
                            " hand: cannot back off from its brace: " + why);
    }
    prefix.push_back(hs.pose);
    start = pre;
  }

  const Eigen::Vector3d lift = o.lift_height * hands.up_C();
  const Eigen::Isometry3d home = hands.homePose(h);
  CandidateSearch search;
  for (size_t i : ctx.order(cands, start)) {
    const GraspCandidate& c = cands[i];
    const Eigen::Isometry3d pre = c.preGraspPose();
    Eigen::Isometry3d lifted = c.X_CH;
    lifted.translation() += lift;
    if (!ctx.reachable(h, {c.X_CH, pre, lifted}, &search)) continue;
    const HandQuery qa = ctx.query(h, c.opening, object);
    HandQuery ql = ctx.query(h, c.opening, -1);
    ql.carried =
        CarriedObject{object, obj.primitive.transformed(c.X_CH.inverse()), o.carried_shrink};
    std::string why;
    bool ok = false;
    if (!motion.poseValid(qa, c.X_CH, &why)) {
      search.rejections.add("grasp pose " + hitOf(why));
    } else if (!motion.poseValid(qa, pre, &why)) {
      search.rejections.add("pre-grasp pose " + hitOf(why));
    } else if (!motion.straightMotionValid(qa, pre, c.X_CH, &why)) {
      search.rejections.add("approach " + hitOf(why));
    } else {
      world.setObjectPresent(object, false);
      ok = motion.straightMotionValid(ql, c.X_CH, lifted, &why);
      world.setObjectPresent(object, true);
      if (!ok) search.rejections.add("lift " + hitOf(why));
    }
    if (!ok) {
      ++stats.candidates_rejected_collision;
      continue;
    }
    ++search.collision_free;
    if (search.planned >= o.max_planned_candidates) break;
    ++search.planned;
    const PlannedPath approach = ctx.planPath(qa, start, pre);
    if (!approach.found()) {
      search.last_path = approach.message;
      continue;
    }
    const double grasp_time = secondsSince(t0);
    const auto t1 = Clock::now();
    world.setObjectPresent(object, false);
    const PlannedPath retreat = ctx.planPath(ql, lifted, home);
    world.setObjectPresent(object, true);
    if (!retreat.found()) {
      search.last_path = "retreat: " + retreat.message;
      continue;
    }
    Outcome out;
    out.ok = true;
    out.hand = h;
    out.object = object;
    GraspAction g = ctx.action(step, h, GraspActionKind::kGrasp, c, expected);
    g.path = prefix;
    g.path.insert(g.path.end(), approach.waypoints.begin(), approach.waypoints.end());
    g.path.push_back(c.X_CH);
    g.path_length = pathLength(g.path, hands.radius());
    g.planning_time = grasp_time;
    GraspAction l = ctx.action(step, h, GraspActionKind::kLift, c, expected);
    l.path = {c.X_CH};
    l.path.insert(l.path.end(), retreat.waypoints.begin(), retreat.waypoints.end());
    l.path_length = pathLength(l.path, hands.radius());
    l.planning_time = secondsSince(t1);
    out.length = g.path_length + l.path_length;
    out.actions.push_back(std::move(g));
    out.actions.push_back(std::move(l));
    return out;
  }
  return ctx.searchFailure(h, object, GraspActionKind::kGrasp, cands.size(), search);
}

}  // namespace cairn::planner::detail
