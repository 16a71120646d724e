#include "cairn/checker/plan_check_report.h"

#include <iomanip>
#include <sstream>

namespace cairn::checker {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

nlohmann::json toJson(const std::vector<ObjectProbability>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (const ObjectProbability& o : v) out.push_back({{"object", o.object}, {"p", o.p}});
  return out;
}

std::string ids(const std::vector<int>& v) {
  if (v.empty()) return "-";
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + std::to_string(v[i]);
  return s;
}

std::string fixed(double v, int precision) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

}  // namespace

std::string PlanCheckReport::text() const {
  std::ostringstream out;
  out << "plan check of " << (source.empty() ? "the schedule" : source) << ": " << steps.size()
      << " removal step" << (steps.size() == 1 ? "" : "s") << ", M = " << samples
      << " sampled scenes (seed " << seed << (standing ? ", standing: " + std::to_string(stood) +
                                                          " of " + std::to_string(drawn) +
                                                          " draws stood"
                                                    : std::string(", paper's posterior"))
      << "), epsilon " << fixed(epsilon, 3) << "\n"
      << "paths checked every " << fixed(max_translation_step * 1000.0, 1) << " mm / "
      << fixed(max_rotation_step / kDegree, 1) << " deg (no hand point moves more than "
      << fixed(sweep_bound * 1000.0, 1) << " mm between checks), " << poses_checked
      << " poses";
  if (physics) {
    out << "; physics on " << physics_samples << " samples (" << physics_unsettled
        << " did not settle, " << physics_collapsed << " collapsed before any removal)";
  }
  out << "\n\n";
  out << std::left << std::setw(6) << "step" << std::setw(8) << "remove" << std::setw(7)
      << "hand" << std::setw(7) << "brace" << std::setw(9) << "release" << std::setw(10)
      << "paths" << std::setw(8) << "risk" << std::setw(10) << "unbraced";
  if (physics) out << std::setw(9) << "falls";
  out << "verdict\n";
  for (const StepCheck& c : steps) {
    out << std::left << std::setw(6) << c.index << std::setw(8) << c.remove << std::setw(7)
        << planner::toString(c.hand) << std::setw(7) << ids(c.brace) << std::setw(9)
        << ids(c.released) << std::setw(10) << (c.collision_free ? "free" : "COLLIDE")
        << std::setw(8) << fixed(c.risk, 3) << std::setw(10) << fixed(c.risk_unbraced, 3);
    if (physics) out << std::setw(9) << (c.physics ? fixed(c.physics->fall_fraction, 3) : "-");
    out << (c.safe ? "ok" : "UNSAFE") << "\n";
  }
  if (!final_releases.objects.empty()) {
    out << "end   release " << ids(final_releases.objects) << ": paths "
        << (final_releases.collision_free ? "free" : "COLLIDE") << ", risk "
        << fixed(final_releases.risk, 3);
    if (final_releases.fall_fraction) out << ", falls " << fixed(*final_releases.fall_fraction, 3);
    out << (final_releases.safe ? "  ok" : "  UNSAFE") << "\n";
  }
  if (!held_at_end.empty()) out << "held at the end: " << ids(held_at_end) << "\n";
  bool any = false;
  for (const StepCheck& c : steps) {
    for (const std::string& p : c.problems) {
      if (!any) out << "\n";
      any = true;
      out << "step " << c.index << ": " << p << "\n";
    }
  }
  for (const std::string& p : final_releases.problems) {
    if (!any) out << "\n";
    any = true;
    out << "end: " << p << "\n";
  }
  for (const std::string& p : problems) {
    if (!any) out << "\n";
    any = true;
    out << "schedule: " << p << "\n";
  }
  for (const std::string& w : warnings) {
    if (!any) out << "\n";
    any = true;
    out << "warning: " << w << "\n";
  }
  out << "\nverdict: " << (safe ? "SAFE" : "UNSAFE");
  if (!safe) out << " - first failure: " << first_failure;
  out << "\nchecked in " << fixed(total_time, 3) << " s (paths " << fixed(collision_time, 3)
      << " s, risk " << fixed(risk_time, 3) << " s";
  if (physics) out << ", physics " << fixed(physics_time, 3) << " s";
  out << ")\n";
  return out.str();
}

nlohmann::json toJson(const PlanCheckReport& r) {
  nlohmann::json steps = nlohmann::json::array();
  for (const StepCheck& c : r.steps) {
    nlohmann::json physics = nullptr;
    if (c.physics) {
      physics = {{"samples", c.physics->samples},
                 {"fall_fraction", c.physics->fall_fraction},
                 {"fallen", toJson(c.physics->fallen)}};
    }
    steps.push_back({{"index", c.index},
                     {"remove", c.remove},
                     {"hand", planner::toString(c.hand)},
                     {"brace", c.brace},
                     {"released", c.released},
                     {"actions", c.actions},
                     {"collision_free", c.collision_free},
                     {"collision", c.collision},
                     {"poses_checked", c.poses_checked},
                     {"risk", c.risk},
                     {"risk_ok", c.risk_ok},
                     {"at_risk", toJson(c.at_risk)},
                     {"risk_unbraced", c.risk_unbraced},
                     {"would_move", toJson(c.would_move)},
                     {"brace_needed", c.brace_needed},
                     {"brace_present", c.brace_present},
                     {"suggested_brace", c.suggested_brace},
                     {"suggested_brace_risk", c.suggested_brace_risk},
                     {"physics", physics},
                     {"safe", c.safe},
                     {"problems", c.problems}});
  }
  const FinalReleaseCheck& f = r.final_releases;
  nlohmann::json final_releases = {{"objects", f.objects},
                                   {"risk", f.risk},
                                   {"at_risk", toJson(f.at_risk)},
                                   {"collision_free", f.collision_free},
                                   {"collision", f.collision},
                                   {"fall_fraction", nullptr},
                                   {"safe", f.safe},
                                   {"problems", f.problems}};
  if (f.fall_fraction) final_releases["fall_fraction"] = *f.fall_fraction;
  return {{"format", PlanCheckReport::kFormat},
          {"source", r.source},
          {"safe", r.safe},
          {"first_failing_step", r.first_failing_step},
          {"first_failure", r.first_failure},
          {"problems", r.problems},
          {"warnings", r.warnings},
          {"options",
           {{"samples", r.samples},
            {"seed", r.seed},
            {"standing", r.standing},
            {"drawn", r.drawn},
            {"stood", r.stood},
            {"epsilon", r.epsilon},
            {"physics", r.physics},
            {"physics_samples", r.physics_samples},
            {"physics_epsilon", r.physics_epsilon},
            {"max_translation_step", r.max_translation_step},
            {"max_rotation_step", r.max_rotation_step},
            {"hand_margin", r.hand_margin}}},
          {"sweep_bound", r.sweep_bound},
          {"poses_checked", r.poses_checked},
          {"steps", steps},
          {"final_releases", final_releases},
          {"held_at_end", r.held_at_end},
          {"physics_unsettled", r.physics_unsettled},
          {"physics_collapsed", r.physics_collapsed},
          {"timing",
           {{"collision_s", r.collision_time},
            {"risk_s", r.risk_time},
            {"physics_s", r.physics_time},
            {"total_s", r.total_time}}}};
}

}  // namespace cairn::checker
