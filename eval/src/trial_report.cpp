#include "cairn/eval/trial_report.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace cairn::eval {

double PolicySummary::completedPercent() const {
  return scenes > 0 ? 100.0 * completed_no_collapse / scenes : 0.0;
}

double PolicySummary::collapsesPer100Removals() const {
  return removals > 0 ? 100.0 * collapses / removals : 0.0;
}

std::vector<PolicySummary> summarize(const std::vector<SceneTrial>& scenes,
                                     const std::vector<PolicyRun>& runs) {
  std::vector<PolicySummary> out;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    PolicySummary s;
    s.run = runs[r];
    for (const SceneTrial& scene : scenes) {
      const SceneRun& run = scene.runs.at(r);
      if (run.end == "no target") continue;
      ++s.scenes;
      s.completed_no_collapse += run.completedNoCollapse() ? 1 : 0;
      s.collapses += run.collapses();
      s.removals += run.removals();
      s.disturbed += run.disturbed();
      s.braces += run.braces();
      s.steps += static_cast<int>(run.steps.size());
      for (const TrialStep& step : run.steps) {
        s.refusals += step.refused ? 1 : 0;
        s.refused_unsafe += step.over_cautious ? 1 : 0;
        s.overconfident += !step.refused && step.claimed_safe && step.collapse() ? 1 : 0;
        s.perception_seconds += step.perception_seconds;
        s.planning_seconds += step.planning_seconds;
        s.kept_fits += step.kept_fits;
        s.fitted += step.fitted;
        s.recompleted_fits += step.recompleted_fits;
      }
    }
    out.push_back(s);
  }
  return out;
}

namespace {
std::string ids(const std::vector<int>& v) {
  if (v.empty()) return "-";
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + std::to_string(v[i]);
  return s;
}
}  // namespace

std::string trialTable(const std::vector<PolicySummary>& summaries,
                       const std::vector<SceneTrial>& scenes) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof(line), "%-10s %5s %6s %9s %9s %8s %9s %8s %8s %7s %6s %6s %9s %9s\n",
                "policy", "hands", "scenes", "no-coll%", "coll/100", "removals", "disturbed",
                "refused", "overcaut", "overconf", "braces", "steps", "perc ms", "plan ms");
  out << line;
  for (const PolicySummary& s : summaries) {
    const double steps = s.steps > 0 ? s.steps : 1;
    std::snprintf(line, sizeof(line),
                  "%-10s %5d %6d %9.1f %9.1f %8d %9d %8d %8d %7d %6d %6d %9.1f %9.1f\n",
                  toString(s.run.policy), s.run.hands, s.scenes, s.completedPercent(),
                  s.collapsesPer100Removals(), s.removals, s.disturbed, s.refusals,
                  s.refused_unsafe, s.overconfident, s.braces, s.steps,
                  1e3 * s.perception_seconds / steps, 1e3 * s.planning_seconds / steps);
    out << line;
  }
  bool header = false;
  for (const SceneTrial& scene : scenes) {
    for (const SceneRun& run : scene.runs) {
      if (run.completedNoCollapse() || run.end == "no target") continue;
      if (!header) {
        out << "\nFailed scenes (first collapse or the end):\n";
        header = true;
      }
      out << "  " << scene.name << " " << run.run.key() << ": ";
      const auto c = std::find_if(run.steps.begin(), run.steps.end(),
                                  [](const TrialStep& s) { return s.collapse(); });
      if (c != run.steps.end()) {
        std::string causes;
        for (std::size_t i = 0; i < c->causes.size(); ++i) causes += (i ? "," : "") + c->causes[i];
        out << "step " << c->index + 1 << " remove " << c->remove << " brace " << ids(c->brace)
            << ": moved " << ids(c->disturbed) << " (" << causes << ")";
        if (run.collapses() > 1) out << "; " << run.collapses() << " collapses";
        out << "\n";
      } else {
        out << run.end << " at step " << run.steps.size();
        if (!run.steps.empty() && run.steps.back().refused) {
          out << (run.steps.back().over_cautious ? " (over-cautious)" : "") << ": "
              << run.steps.back().reason;
        }
        out << "\n";
      }
    }
  }
  return out.str();
}

nlohmann::json toJson(const std::vector<PolicySummary>& summaries,
                      const std::vector<SceneTrial>& scenes, const TrialOptions& options) {
  nlohmann::json j;
  j["format"] = "cairn-trials/1";
  const std::string task = toString(options.task);
  j["task"] = task;
  j["labels"] = toString(options.labels);
  nlohmann::json results = nlohmann::json::array();
  for (const PolicySummary& s : summaries) {
    const double steps = s.steps > 0 ? s.steps : 1;
    results.push_back({{"policy", toString(s.run.policy)},
                       {"hands", s.run.hands},
                       {"task", task},
                       {"scenes", s.scenes},
                       {"completed_no_collapse", s.completed_no_collapse},
                       {"completed_no_collapse_pct", s.completedPercent()},
                       {"collapses", s.collapses},
                       {"collapses_per_100_removals", s.collapsesPer100Removals()},
                       {"removals", s.removals},
                       {"disturbed", s.disturbed},
                       {"refusals", s.refusals},
                       {"refused_unsafe", s.refused_unsafe},
                       {"overconfident", s.overconfident},
                       {"braces", s.braces},
                       {"steps", s.steps},
                       {"perception_ms_per_step", 1e3 * s.perception_seconds / steps},
                       {"planning_ms_per_step", 1e3 * s.planning_seconds / steps},
                       {"kept_fits", s.kept_fits},
                       {"fitted", s.fitted},
                       {"recompleted_fits", s.recompleted_fits}});
  }
  j["results"] = results;
  nlohmann::json per_scene = nlohmann::json::object();
  for (const SceneTrial& scene : scenes) {
    nlohmann::json runs = nlohmann::json::object();
    for (const SceneRun& run : scene.runs) {
      nlohmann::json steps = nlohmann::json::array();
      for (const TrialStep& s : run.steps) {
        steps.push_back({{"remove", s.remove},
                         {"brace", s.brace},
                         {"refused", s.refused},
                         {"over_cautious", s.over_cautious},
                         {"claimed_safe", s.claimed_safe},
                         {"risk", s.risk},
                         {"disturbed", s.disturbed},
                         {"fell_off", s.fell_off},
                         {"causes", s.causes},
                         {"reason", s.reason},
                         {"kept_fits", s.kept_fits},
                         {"fitted", s.fitted},
                         {"recompleted_fits", s.recompleted_fits}});
      }
      runs[run.run.key()] = {{"done", run.task_done},
                             {"completed_no_collapse", run.completedNoCollapse()},
                             {"end", run.end},
                             {"collapses", run.collapses()},
                             {"steps", steps}};
    }
    per_scene[scene.name] = {{"category", scene.category},
                             {"objects", scene.objects},
                             {"target", scene.target},
                             {"runs", runs}};
  }
  j["scenes"] = per_scene;
  return j;
}

}  // namespace cairn::eval
