#include "cairn/eval/support_ground_truth.h"

#include <algorithm>

#include "cairn/core/error.h"
#include "cairn/core/scene.h"

namespace cairn::eval {
namespace {

int endpointId(const nlohmann::json& j, const std::string& where) {
  if (j.is_string() && j.get<std::string>() == "table") return kTableId;
  throwInputErrorUnless(j.is_number_integer(), where + ": edge endpoint is neither \"table\" "
                                                       "nor an integer object id");
  return j.get<int>();
}

}  // namespace

SupportGroundTruth supportGroundTruthFromJson(const nlohmann::json& j) {
  throwInputErrorUnless(j.is_object(), "support ground truth is not a JSON object");
  throwInputErrorUnless(j.contains("format") && j["format"] == SupportGroundTruth::kFormat,
                        std::string("support ground truth: format is not \"") +
                            SupportGroundTruth::kFormat + "\"");
  throwInputErrorUnless(j.contains("scenes") && j["scenes"].is_object(),
                        "support ground truth has no \"scenes\" object");
  SupportGroundTruth truth;
  for (const auto& [name, s] : j["scenes"].items()) {
    const std::string where = "support ground truth, scene " + name;
    throwInputErrorUnless(s.is_object(), where + ": not an object");
    SceneSupportTruth scene;
    scene.name = name;
    scene.category = s.value("category", std::string("uncategorized"));
    scene.confidence = s.value("confidence", std::string("certain"));
    throwInputErrorUnless(s.contains("objects") && s["objects"].is_array(),
                          where + ": no \"objects\" array");
    for (const auto& o : s["objects"]) {
      throwInputErrorUnless(o.is_number_integer() && o.get<int>() >= 2,
                            where + ": object ids must be integers >= 2");
      scene.objects.push_back(o.get<int>());
    }
    std::sort(scene.objects.begin(), scene.objects.end());
    throwInputErrorUnless(
        std::adjacent_find(scene.objects.begin(), scene.objects.end()) == scene.objects.end(),
        where + ": an object id appears twice");
    auto known = [&](int id) {
      return std::binary_search(scene.objects.begin(), scene.objects.end(), id);
    };
    throwInputErrorUnless(s.contains("support") && s["support"].is_array(),
                          where + ": no \"support\" array");
    for (const auto& e : s["support"]) {
      throwInputErrorUnless(e.is_array() && e.size() == 2, where + ": an edge is not [A, B]");
      const int a = endpointId(e[0], where);
      const int b = endpointId(e[1], where);
      throwInputErrorUnless(a == kTableId || known(a),
                            where + ": edge names unknown object " + std::to_string(a));
      throwInputErrorUnless(b != kTableId, where + ": an edge points into the table");
      throwInputErrorUnless(known(b), where + ": edge names unknown object " + std::to_string(b));
      throwInputErrorUnless(a != b, where + ": self edge on object " + std::to_string(a));
      scene.support.emplace_back(a, b);
    }
    truth.scenes.emplace(name, std::move(scene));
  }
  return truth;
}

nlohmann::json toJson(const SupportGroundTruth& truth) {
  nlohmann::json scenes = nlohmann::json::object();
  for (const auto& [name, s] : truth.scenes) {
    nlohmann::json edges = nlohmann::json::array();
    for (const auto& [a, b] : s.support) {
      edges.push_back({a == kTableId ? nlohmann::json("table") : nlohmann::json(a), b});
    }
    scenes[name] = {{"category", s.category},
                    {"objects", s.objects},
                    {"support", edges},
                    {"confidence", s.confidence}};
  }
  return {{"format", SupportGroundTruth::kFormat}, {"scenes", scenes}};
}

}  // namespace cairn::eval
