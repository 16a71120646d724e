#include "cairn/reasoning/removal_plan.h"

#include <algorithm>
#include <cmath>

#include "cairn/core/error.h"
#include "cairn/core/json.h"
#include "cairn/core/json_read.h"
#include "cairn/core/limits.h"

namespace cairn::reasoning {
namespace {

double probability(const nlohmann::json& j, const std::string& what) {
  throwInputErrorUnless(j.is_number(), what + " is not a number");
  const double v = j.get<double>();
  throwInputErrorUnless(std::isfinite(v) && v >= 0.0 && v <= 1.0,
                        what + " is not a probability in [0, 1]");
  return v;
}

int objectId(const nlohmann::json& j, const std::string& what) { return jsonObjectId(j, what); }

std::vector<int> ids(const nlohmann::json& j, const std::string& what) {
  throwInputErrorUnless(j.is_array(), what + " is not an array of object ids");
  requireJsonSizeAtMost(j, limits::kMaxObjects, "kMaxObjects", what);
  std::vector<int> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    out.push_back(objectId(j[i], what + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::vector<double> probabilities(const nlohmann::json& j, const std::string& what) {
  throwInputErrorUnless(j.is_array(), what + " is not an array of probabilities");
  requireJsonSizeAtMost(j, limits::kMaxObjects, "kMaxObjects", what);
  std::vector<double> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    out.push_back(probability(j[i], what + "[" + std::to_string(i) + "]"));
  }
  return out;
}

bool boolean(const nlohmann::json& j, const std::string& what) {
  throwInputErrorUnless(j.is_boolean(), what + " is not true or false");
  return j.get<bool>();
}

// Optional list pair (ids, probabilities) of equal length.
void idProbabilities(const nlohmann::json& s, const char* id_name, const char* p_name,
                     const std::string& where, std::vector<int>* out_ids,
                     std::vector<double>* out_p) {
  if (s.contains(id_name)) *out_ids = ids(s[id_name], where + "." + id_name);
  if (s.contains(p_name)) *out_p = probabilities(s[p_name], where + "." + p_name);
  if (out_p->empty() && !out_ids->empty()) return;  // probabilities are optional
  throwInputErrorUnless(
      out_ids->size() == out_p->size(),
      where + ": \"" + p_name + "\" does not match \"" + id_name + "\" in length");
}

}  // namespace

const char* toString(RemovalTask::Kind kind) {
  return kind == RemovalTask::Kind::kClear ? "clear" : "retrieve";
}

double RemovalPlan::totalRisk() const {
  double sum = 0.0;
  for (const auto& s : steps) sum += s.risk;
  return sum;
}

double RemovalPlan::maxRisk() const {
  double worst = 0.0;
  for (const auto& s : steps) worst = std::max(worst, s.risk);
  return worst;
}

nlohmann::json toJson(const RemovalPlan& plan) {
  nlohmann::json task = {{"kind", toString(plan.task.kind)}};
  if (plan.task.kind == RemovalTask::Kind::kRetrieve) task["target"] = plan.task.target;
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : plan.steps) {
    steps.push_back({{"remove", s.remove},
                     {"brace", s.brace},
                     {"release", s.release},
                     {"risk", s.risk},
                     {"safe", s.safe},
                     {"reason", s.reason},
                     {"would_move", s.would_move},
                     {"would_move_probability", s.would_move_probability},
                     {"at_risk", s.at_risk},
                     {"at_risk_probability", s.at_risk_probability}});
  }
  return {{"format", RemovalPlan::kFormat},
          {"task", task},
          {"objects", plan.objects},
          {"epsilon", plan.epsilon},
          {"hands", plan.hands},
          {"samples", plan.samples},
          {"seed", plan.seed},
          {"model", plan.model},
          {"search", plan.search},
          {"optimal", plan.optimal},
          {"steps", steps},
          {"complete", plan.complete},
          {"held_at_end", plan.held_at_end},
          {"release_risk", plan.release_risk}};
}

RemovalPlan removalPlanFromJson(const nlohmann::json& j) {
  const std::string what = "removal plan";
  throwInputErrorUnless(j.is_object(), what + " is not a JSON object");
  throwInputErrorUnless(j.contains("format") && j["format"] == RemovalPlan::kFormat,
                        what + ": format is not \"" + RemovalPlan::kFormat + "\"");
  RemovalPlan plan;

  const nlohmann::json& task = jsonField(j, "task", what);
  const nlohmann::json& kind = jsonField(task, "kind", what + ".task");
  throwInputErrorUnless(kind.is_string() && (kind == "clear" || kind == "retrieve"),
                        what + ".task.kind is neither \"clear\" nor \"retrieve\"");
  if (kind == "retrieve") {
    plan.task = RemovalTask::retrieve(
        objectId(jsonField(task, "target", what + ".task"), what + ".task.target"));
  }

  if (j.contains("objects")) plan.objects = ids(j["objects"], what + ".objects");
  if (j.contains("epsilon")) plan.epsilon = probability(j["epsilon"], what + ".epsilon");
  if (j.contains("hands")) {
    // Bounded by the objects a hand could brace: more hands than objects brace nothing more.
    plan.hands = static_cast<int>(
        jsonInteger(j["hands"], what + ".hands", 1, static_cast<std::int64_t>(limits::kMaxObjects)));
  }
  if (j.contains("samples")) {
    plan.samples = static_cast<int>(jsonInteger(j["samples"], what + ".samples", 0,
                                                static_cast<std::int64_t>(limits::kMaxSamples)));
  }
  if (j.contains("seed")) plan.seed = jsonUnsigned(j["seed"], what + ".seed");
  if (j.contains("model")) {
    throwInputErrorUnless(j["model"].is_string(), what + ".model is not a string");
    plan.model = j["model"].get<std::string>();
  }
  if (j.contains("search")) {
    throwInputErrorUnless(j["search"].is_string(), what + ".search is not a string");
    plan.search = j["search"].get<std::string>();
  }
  if (j.contains("optimal")) plan.optimal = boolean(j["optimal"], what + ".optimal");

  const nlohmann::json& steps = jsonField(j, "steps", what);
  throwInputErrorUnless(steps.is_array(), what + ".steps is not an array");
  requireJsonSizeAtMost(steps, limits::kMaxSteps, "kMaxSteps", what + ".steps");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string where = what + ".steps[" + std::to_string(i) + "]";
    const nlohmann::json& s = steps[i];
    RemovalStep step;
    step.remove = objectId(jsonField(s, "remove", where), where + ".remove");
    step.brace = ids(jsonField(s, "brace", where), where + ".brace");
    step.risk = probability(jsonField(s, "risk", where), where + ".risk");
    step.safe = boolean(jsonField(s, "safe", where), where + ".safe");
    if (s.contains("release")) step.release = ids(s["release"], where + ".release");
    if (s.contains("reason")) {
      throwInputErrorUnless(s["reason"].is_string(), where + ".reason is not a string");
      step.reason = s["reason"].get<std::string>();
    }
    idProbabilities(s, "would_move", "would_move_probability", where, &step.would_move,
                    &step.would_move_probability);
    idProbabilities(s, "at_risk", "at_risk_probability", where, &step.at_risk,
                    &step.at_risk_probability);
    throwInputErrorUnless(static_cast<int>(step.brace.size()) <= plan.hands - 1,
                          where + " braces " + std::to_string(step.brace.size()) +
                              " objects but only " + std::to_string(plan.hands - 1) +
                              " hand(s) can brace");
    throwInputErrorUnless(
        std::find(step.brace.begin(), step.brace.end(), step.remove) == step.brace.end(),
        where + " braces the object it removes (" + std::to_string(step.remove) + ")");
    plan.steps.push_back(std::move(step));
  }
  plan.complete = boolean(jsonField(j, "complete", what), what + ".complete");
  if (j.contains("held_at_end")) plan.held_at_end = ids(j["held_at_end"], what + ".held_at_end");
  if (j.contains("release_risk")) {
    plan.release_risk = probability(j["release_risk"], what + ".release_risk");
  }
  return plan;
}

}  // namespace cairn::reasoning
