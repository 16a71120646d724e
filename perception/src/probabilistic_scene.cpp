#include "cairn/perception/probabilistic_scene.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "cairn/core/error.h"
#include "cairn/core/json_read.h"
#include "cairn/core/limits.h"
#include "cairn/core/json.h"

namespace cairn::perception {
namespace {

std::string objectName(const nlohmann::json& o, std::size_t index) {
  if (o.is_object() && o.contains("id") && o["id"].is_number_integer())
    return "object " + std::to_string(o["id"].get<long long>());
  return "objects[" + std::to_string(index) + "]";
}

double finiteNumber(const nlohmann::json& j, const std::string& what) {
  if (!j.is_number()) throw InputError(what + " is not a number");
  const double v = j.get<double>();
  throwInputErrorUnless(std::isfinite(v), what + " is not finite");
  return v;
}

int integer(const nlohmann::json& j, const std::string& what, long long lo, long long hi) {
  if (!j.is_number_integer()) throw InputError(what + " is not an integer");
  const long long v = j.get<long long>();
  throwInputErrorUnless(v >= lo && v <= hi, what + " is out of range");
  return static_cast<int>(v);
}

nlohmann::json objectToJson(const ObjectDistribution& o) {
  nlohmann::json j = {{"id", o.id}, {"point_count", o.point_count}, {"fit", o.fit}};
  if (!o.problem.empty()) j["problem"] = o.problem;
  if (!o.fit) return j;
  const PrimitiveDistribution& d = o.distribution;
  nlohmann::json p = nlohmann::json::object();
  nlohmann::json types = nlohmann::json::object();
  for (int t = 0; t < kPrimitiveTypeCount; ++t) {
    const PrimitiveType type = static_cast<PrimitiveType>(t);
    p[toString(type)] = d.probability(type);
    const auto& g = d.gaussian(type);
    if (!g) continue;
    types[toString(type)] = {
        {"hypotheses", g->hypotheses},
        {"effective_samples", g->effective_samples},
        {"mean", toJson(g->mean)},
        {"covariance", toJson(Eigen::MatrixXd(g->covariance))},
        {"mean_primitive", toJson(Primitive::fromState(type, g->mean))},
    };
    if (const auto& r = d.reachGaussian(type)) {
      types[toString(type)]["reach"] = {
          {"mean", toJson(r->mean)},
          {"covariance", toJson(Eigen::MatrixXd(r->covariance))},
      };
    }
  }
  j["type_probability"] = p;
  j["types"] = types;
  j["most_likely"] = toString(d.mostLikelyType());
  if (o.best) j["best"] = toJson(*o.best);
  return j;
}

ObjectDistribution objectFromJson(const nlohmann::json& j, const std::string& where) {
  ObjectDistribution o;
  o.id = integer(jsonField(j, "id", where), where + " id", 0, 2147483647);
  o.point_count = integer(jsonField(j, "point_count", where), where + " point_count", 0, 2147483647);
  const nlohmann::json& fit = jsonField(j, "fit", where);
  if (!fit.is_boolean()) throw InputError(where + " fit is not true/false");
  o.fit = fit.get<bool>();
  if (j.contains("problem")) {
    if (!j["problem"].is_string()) throw InputError(where + " problem is not a string");
    o.problem = j["problem"].get<std::string>();
  }
  if (!o.fit) return o;
  const nlohmann::json& p = jsonField(j, "type_probability", where);
  const nlohmann::json& types = jsonField(j, "types", where);
  if (!types.is_object()) throw InputError(where + " types is not a JSON object");
  std::array<double, kPrimitiveTypeCount> prob{};
  std::array<std::optional<TypeGaussian>, kPrimitiveTypeCount> gaussians, reach;
  for (int t = 0; t < kPrimitiveTypeCount; ++t) {
    const PrimitiveType type = static_cast<PrimitiveType>(t);
    const std::string name = toString(type);
    prob[t] = finiteNumber(jsonField(p, name.c_str(), where + " type_probability"),
                           where + " P(" + name + ")");
    if (!types.contains(name)) continue;
    const nlohmann::json& g = types[name];
    const std::string gw = where + " " + name;
    const int n = stateDimension(type);
    TypeGaussian gauss;
    gauss.type = type;
    gauss.hypotheses = integer(jsonField(g, "hypotheses", gw), gw + " hypotheses", 0, 2147483647);
    gauss.effective_samples =
        finiteNumber(jsonField(g, "effective_samples", gw), gw + " effective_samples");
    gauss.mean = vectorFromJson(jsonField(g, "mean", gw), gw + " mean", n);
    gauss.covariance = matrixFromJson(jsonField(g, "covariance", gw), gw + " covariance", n, n);
    if (g.contains("reach")) {  // optional (written since the standing-scene model)
      const nlohmann::json& r = g["reach"];
      const std::string rw = gw + " reach";
      TypeGaussian alt = gauss;
      alt.mean = vectorFromJson(jsonField(r, "mean", rw), rw + " mean", n);
      alt.covariance = matrixFromJson(jsonField(r, "covariance", rw), rw + " covariance", n, n);
      reach[t] = std::move(alt);
    }
    gaussians[t] = gauss;
  }
  try {
    o.distribution = PrimitiveDistribution(prob, gaussians, reach);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  if (j.contains("best") && !j["best"].is_null()) {
    try {
      o.best = primitiveFromJson(j["best"]);
    } catch (const InputError& e) {
      throw InputError(where + " best: " + e.what());
    }
  }
  return o;
}

}  // namespace

Scene ProbabilisticScene::sample(Rng& rng) const { return sample(rng, false); }

Scene ProbabilisticScene::sample(Rng& rng, bool reach) const {
  Scene s;
  s.table = table;
  s.gravity = gravity;
  s.objects.reserve(objects.size());  // once per sampled scene, m of them per graph
  for (const ObjectDistribution& o : objects)
    if (o.fit) s.objects.push_back(SceneObject{o.id, o.distribution.sample(rng, reach)});
  return s;
}

Scene ProbabilisticScene::bestScene() const {
  Scene s;
  s.table = table;
  s.gravity = gravity;
  for (const ObjectDistribution& o : objects)
    if (o.fit)
      s.objects.push_back(SceneObject{o.id, o.best ? *o.best : o.distribution.mostLikely()});
  return s;
}

Scene ProbabilisticScene::meanScene() const {
  Scene s;
  s.table = table;
  s.gravity = gravity;
  for (const ObjectDistribution& o : objects)
    if (o.fit) s.objects.push_back(SceneObject{o.id, o.distribution.mostLikely()});
  return s;
}

nlohmann::json toJson(const ProbabilisticScene& scene) {
  nlohmann::json objects = nlohmann::json::array();
  for (const ObjectDistribution& o : scene.objects) objects.push_back(objectToJson(o));
  return {{"format", ProbabilisticScene::kFormat},
          {"source", scene.source},
          {"table", toJson(scene.table)},
          {"gravity", toJson(Eigen::VectorXd(scene.gravity))},
          {"objects", objects}};
}

ProbabilisticScene probabilisticSceneFromJson(const nlohmann::json& j) {
  const std::string where = "probabilistic scene";
  const nlohmann::json& format = jsonField(j, "format", where);
  if (!format.is_string()) throw InputError(where + ": format is not a string");
  const std::string f = format.get<std::string>();
  throwInputErrorUnless(
      f == ProbabilisticScene::kFormat,
      where + ": format \"" + f + "\" is not \"" + ProbabilisticScene::kFormat + "\"");
  ProbabilisticScene s;
  if (j.contains("source")) {
    if (!j["source"].is_string()) throw InputError(where + ": source is not a string");
    s.source = j["source"].get<std::string>();
  }
  try {
    s.table = tableFromJson(jsonField(j, "table", where));
  } catch (const InputError& e) {
    throw InputError(where + " table: " + e.what());
  }
  const std::string table_problem = s.table.problem();
  throwInputErrorUnless(table_problem.empty(), where + " table: " + table_problem);
  s.gravity = vectorFromJson(jsonField(j, "gravity", where), where + " gravity", 3);
  throwInputErrorUnless(s.gravity.norm() > 0.0, where + ": gravity is zero");
  const nlohmann::json& objects = jsonField(j, "objects", where);
  if (!objects.is_array()) throw InputError(where + ": objects is not an array");
  requireJsonSizeAtMost(objects, limits::kMaxObjects, "kMaxObjects", where + " objects");
  for (std::size_t i = 0; i < objects.size(); ++i)
    s.objects.push_back(objectFromJson(objects[i], where + " " + objectName(objects[i], i)));
  std::sort(s.objects.begin(), s.objects.end(),
            [](const ObjectDistribution& a, const ObjectDistribution& b) { return a.id < b.id; });
  for (std::size_t i = 1; i < s.objects.size(); ++i)
    throwInputErrorUnless(s.objects[i].id != s.objects[i - 1].id,
                          where + ": object id " + std::to_string(s.objects[i].id) + " repeats");
  return s;
}

}  // namespace cairn::perception
