#include "message_json.h"

namespace cairn::interop {
namespace {

using nlohmann::json;

json header(const cairn_msgs::msg::Header& h) {
  return {{"stamp_sec", h.stamp().sec()},
          {"stamp_nanosec", h.stamp().nanosec()},
          {"frame_id", h.frame_id()},
          {"scene_seq", h.scene_seq()},
          {"source", h.source()}};
}

template <class T, class F>
json each(const std::vector<T>& v, F f) {
  json a = json::array();
  for (const T& x : v) a.push_back(f(x));
  return a;
}

json pose(const geometry_msgs::msg::Pose& p) {
  return {p.position().x(),    p.position().y(),    p.position().z(),   p.orientation().x(),
          p.orientation().y(), p.orientation().z(), p.orientation().w()};
}

}  // namespace

json toJson(const cairn_msgs::msg::SupportGraph& g) {
  const auto& t = g.table();
  json objects = each(g.objects(), [](const cairn_msgs::msg::ObjectDistribution& d) {
    const auto& p = d.type_probability();
    return json{{"id", d.id()},
                {"label", d.label()},
                {"point_count", d.point_count()},
                {"fit", d.fit()},
                {"problem", d.problem()},
                {"type_probability", {p[0], p[1], p[2]}},
                {"gaussians", each(d.gaussians(),
                                   [](const cairn_msgs::msg::TypeGaussian& x) {
                                     return json{{"type", x.type()},
                                                 {"dimension", x.dimension()},
                                                 {"mean", x.mean()},
                                                 {"covariance", x.covariance()},
                                                 {"hypotheses", x.hypotheses()},
                                                 {"effective_samples", x.effective_samples()},
                                                 {"reach_mean", x.reach_mean()},
                                                 {"reach_covariance", x.reach_covariance()}};
                                   })},
                {"best", each(d.best(), [](const cairn_msgs::msg::Primitive& x) {
                   return json{{"type", x.type()}, {"state", x.state()}};
                 })}};
  });
  return {{"header", header(g.header())},
          {"table_normal", {t.normal().x(), t.normal().y(), t.normal().z()}},
          {"table_offset", t.offset()},
          {"table_hull", each(t.hull(),
                              [](const geometry_msgs::msg::Point& p) {
                                return json{p.x(), p.y(), p.z()};
                              })},
          {"gravity", {g.gravity().x(), g.gravity().y(), g.gravity().z()}},
          {"objects", objects},
          {"object_ids", g.object_ids()},
          {"probabilistic", g.probabilistic()},
          {"method", g.method()},
          {"samples", g.samples()},
          {"seed", g.seed()},
          {"failed_samples", g.failed_samples()},
          {"lp_failures", g.lp_failures()},
          {"edges", each(g.edges(),
                         [](const cairn_msgs::msg::SupportEdge& e) {
                           return json{{"supporter", e.supporter()},
                                       {"supported", e.supported()},
                                       {"probability", e.probability()},
                                       {"count", e.count()}};
                         })},
          {"sample_edge_offsets", g.sample_edge_offsets()},
          {"sample_edge_indices", g.sample_edge_indices()},
          {"warnings", g.warnings()},
          {"standing", g.standing()},
          {"conditioned", g.conditioned()},
          {"drawn", g.drawn()},
          {"stood", g.stood()},
          {"stood_as_drawn", g.stood_as_drawn()},
          {"redraws", g.redraws()},
          {"repair_analyses", g.repair_analyses()},
          {"sample_draws", g.sample_draws()},
          {"sample_redraw_offsets", g.sample_redraw_offsets()},
          {"sample_redraw_objects", g.sample_redraw_objects()},
          {"sample_redraw_attempts", g.sample_redraw_attempts()}};
}

json toJson(const cairn_msgs::msg::RemovalPlan& p) {
  return {{"header", header(p.header())},
          {"request_id", p.request_id()},
          {"task", p.task()},
          {"target_id", p.target_id()},
          {"objects", p.objects()},
          {"steps", each(p.steps(),
                         [](const cairn_msgs::msg::RemovalStep& s) {
                           return json{{"remove", s.remove()},
                                       {"brace", s.brace()},
                                       {"release", s.release()},
                                       {"risk", s.risk()},
                                       {"safe", s.safe()},
                                       {"reason", s.reason()},
                                       {"would_move", s.would_move()},
                                       {"would_move_probability", s.would_move_probability()},
                                       {"at_risk", s.at_risk()},
                                       {"at_risk_probability", s.at_risk_probability()}};
                         })},
          {"complete", p.complete()},
          {"held_at_end", p.held_at_end()},
          {"epsilon", p.epsilon()},
          {"hands", p.hands()},
          {"samples", p.samples()},
          {"seed", p.seed()},
          {"model", p.model()},
          {"search", p.search()},
          {"optimal", p.optimal()}};
}

json toJson(const cairn_msgs::msg::GraspSchedule& s) {
  return {{"header", header(s.header())},
          {"request_id", s.request_id()},
          {"actions", each(s.actions(),
                           [](const cairn_msgs::msg::GraspAction& a) {
                             return json{{"hand", a.hand()},
                                         {"action", a.action()},
                                         {"object_id", a.object_id()},
                                         {"grasp_pose", pose(a.grasp_pose())},
                                         {"path", each(a.path(), pose)},
                                         {"planning_time", a.planning_time()},
                                         {"expected_success", a.expected_success()},
                                         {"planned", a.planned()},
                                         {"reason", a.reason()}};
                           })},
          {"complete", s.complete()}};
}

}  // namespace cairn::interop
