#include "cairn/components/component_config.h"

#include <filesystem>
#include <fstream>
#include <limits>
#include <type_traits>

#include "cairn/core/error.h"
#include "cairn/core/json.h"
#include "cairn/core/json_read.h"

namespace cairn::components {
namespace {

namespace fs = std::filesystem;


const nlohmann::json& section(const nlohmann::json& j, const char* key, const std::string& where) {
  static const nlohmann::json empty = nlohmann::json::object();
  if (!j.contains(key)) return empty;
  const nlohmann::json& s = j.at(key);
  throwInputErrorUnless(s.is_object(), where + "." + key + ": not an object");
  return s;
}

std::string resolve(const std::string& path, const std::string& base_dir) {
  if (path.empty() || base_dir.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(base_dir) / path).lexically_normal().string();
}

void readPerception(const nlohmann::json& p, const std::string& base_dir,
                    PerceptionComponentOptions* o) {
  const std::string w = "perception";
  const nlohmann::json& in = section(p, "input", w);
  PerceptionInput& input = o->input;
  int kinds = 0;
  if (in.contains("pcd")) {
    input.kind = PerceptionInput::Kind::kPcdFile;
    readJsonField(in, "pcd", w + ".input", &input.path);
    input.path = resolve(input.path, base_dir);
    ++kinds;
  }
  if (in.contains("directory")) {
    input.kind = PerceptionInput::Kind::kPcdDirectory;
    readJsonField(in, "directory", w + ".input", &input.path);
    input.path = resolve(input.path, base_dir);
    ++kinds;
  }
  if (in.contains("topic")) {
    input.kind = PerceptionInput::Kind::kTopic;
    readJsonField(in, "topic", w + ".input", &input.topic);
    ++kinds;
  }
  throwInputErrorUnless(kinds <= 1, w + ".input: give one of pcd, directory, topic");
  readJsonField(in, "loop", w + ".input", &input.loop);
  readJsonField(in, "silence_timeout_s", w + ".input", &input.silence_timeout_s);
  readJsonField(p, "rate_hz", w, &input.rate_hz);

  std::string labels = toString(o->scene.labels);
  readJsonField(p, "labels", w, &labels);
  o->scene.labels = perception::labelSchemeFromString(labels);
  if (p.contains("gravity")) o->scene.gravity = vectorFromJson(p.at("gravity"), w + ".gravity", 3);
  readJsonField(p, "first_sequence", w, &o->first_sequence);
  readJsonField(p, "stats_period_s", w, &o->stats_period_s);

  const nlohmann::json& f = section(p, "fitter", w);
  const std::string wf = w + ".fitter";
  perception::FitterOptions& fit = o->fitter;
  readJsonField(f, "iterations", wf, &fit.iterations);
  readJsonField(f, "beta", wf, &fit.beta);
  readJsonField(f, "inlier_threshold", wf, &fit.inlier_threshold);
  readJsonField(f, "scoring_points", wf, &fit.scoring_points);
  readJsonField(f, "completion_points", wf, &fit.completion_points);
  readJsonField(f, "sample_pool", wf, &fit.sample_pool);
  readJsonField(f, "min_points", wf, &fit.min_points);
  readJsonField(f, "max_hidden_extension", wf, &fit.max_hidden_extension);
  readJsonField(f, "table_snap_distance", wf, &fit.table_snap_distance);
  readJsonField(f, "seed", wf, &fit.seed);
  readJsonField(f, "threads", wf, &fit.threads);

  const nlohmann::json& s = section(p, "support", w);
  const std::string ws = w + ".support";
  reasoning::SupportGraphOptions& sup = o->support;
  readJsonField(s, "samples", ws, &sup.samples);
  readJsonField(s, "seed", ws, &sup.seed);
  readJsonField(s, "threads", ws, &sup.threads);
  readJsonField(s, "standing", ws, &sup.standing);  // prob-rest (true) or the paper's prob
  std::string method = toString(sup.method);
  readJsonField(s, "method", ws, &method);
  const auto m = reasoning::supportMethodFromString(method);
  throwInputErrorUnless(m.has_value(), ws + ".method: unknown '" + method + "' (steq, steq-sp)");
  sup.method = *m;
}

void readReasoning(const nlohmann::json& r, ReasoningComponentOptions* o) {
  const std::string w = "reasoning";
  if (r.contains("task")) {
    const nlohmann::json& t = r.at("task");
    if (t.is_null()) {
      o->default_task.reset();
    } else {
      throwInputErrorUnless(t.is_object(), w + ".task: not an object or null");
      std::string kind = "clear";
      readJsonField(t, "kind", w + ".task", &kind);
      if (kind == "clear") {
        o->default_task = reasoning::RemovalTask::clear();
      } else if (kind == "retrieve") {
        int target = -1;
        readJsonField(t, "target", w + ".task", &target);
        o->default_task = reasoning::RemovalTask::retrieve(target);
      } else {
        throw InputError(w + ".task.kind: unknown '" + kind + "' (clear, retrieve)");
      }
    }
  }
  readJsonField(r, "model", w, &o->model);
  readJsonField(r, "stats_period_s", w, &o->stats_period_s);
  const nlohmann::json& p = section(r, "planner", w);
  const std::string wp = w + ".planner";
  readJsonField(p, "hands", wp, &o->planner.hands);
  readJsonField(p, "epsilon", wp, &o->planner.epsilon);
  readJsonField(p, "exact_max_objects", wp, &o->planner.exact_max_objects);
  readJsonField(p, "best_first_budget", wp, &o->planner.best_first_budget);
  readJsonField(p, "max_brace_candidates", wp, &o->planner.max_brace_candidates);
}

void readPlanner(const nlohmann::json& p, PlannerComponentOptions* o) {
  const std::string w = "planner";
  planner::GraspSchedulerOptions& s = o->scheduler;
  readJsonField(p, "motion_planner", w, &s.motion.planner);
  readJsonField(p, "seed", w, &s.seed);
  readJsonField(p, "iteration_budget", w, &s.motion.iteration_budget);
  readJsonField(p, "time_budget_s", w, &s.motion.time_budget);
  readJsonField(p, "lift_height", w, &s.lift_height);
  readJsonField(p, "max_planned_candidates", w, &s.max_planned_candidates);
  readJsonField(p, "sigma", w, &o->inflation.sigma_multiplier);
  readJsonField(p, "stats_period_s", w, &o->stats_period_s);
}

// The "markers" section, shared by perception and reasoning (marker_options.h).
dds::MarkerOptions readMarkers(const nlohmann::json& m) {
  const std::string w = "markers";
  dds::MarkerOptions o;
  readJsonField(m, "enabled", w, &o.enabled);
  std::string frame = toString(o.frame);
  readJsonField(m, "frame", w, &frame);
  o.frame = dds::markerFrameFromString(frame);
  readJsonField(m, "table_frame_id", w, &o.table_frame_id);
  std::string why;
  throwInputErrorUnless(o.isValid(&why), why);
  return o;
}

}  // namespace

ComponentConfig componentConfigFromJson(const nlohmann::json& j, const std::string& base_dir) {
  throwInputErrorUnless(j.is_object(), "config: not a JSON object");
  ComponentConfig c;
  c.dds = dds::ddsSettingsFromJson(section(j, "dds", "config"), base_dir);
  c.perception.dds = c.dds;
  c.reasoning.dds = c.dds;
  c.planner.dds = c.dds;
  readPerception(section(j, "perception", "config"), base_dir, &c.perception);
  readReasoning(section(j, "reasoning", "config"), &c.reasoning);
  readPlanner(section(j, "planner", "config"), &c.planner);
  c.perception.markers = c.reasoning.markers = readMarkers(section(j, "markers", "config"));
  return c;
}

ComponentConfig readComponentConfig(const std::string& path) {
  const nlohmann::json j = readJsonFile(path);  // bounded; a directory is refused
  try {
    return componentConfigFromJson(j, fs::absolute(path).parent_path().string());
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

}  // namespace cairn::components
