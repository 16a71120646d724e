#include "cairn/eval/trial_scene.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cairn/core/error.h"
#include "cairn/core/json.h"

namespace cairn::eval {

namespace {
constexpr const char* kSceneFormat = "cairn-synthetic-scene/1";

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  throwInputErrorUnless(static_cast<bool>(in), path + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ": not valid JSON (" + e.what() + ")");
  }
}

bool isTrialScene(const nlohmann::json& j) {
  return j.is_object() && j.value("format", std::string()) == kSceneFormat;
}

TrialScene trialSceneFromJson(const nlohmann::json& j, const std::string& path) {
  throwInputErrorUnless(isTrialScene(j), path + ": not a " + std::string(kSceneFormat) +
                                             " scene (NAME.json of cairn synth)");
  TrialScene s;
  try {
    s.name = std::filesystem::path(path).stem().string();
    s.scene_W = cairn::sceneFromJson(jsonField(j, "scene_world", "scene"));
    s.X_WC.matrix() = matrixFromJson(jsonField(j, "X_WC", "scene"), "X_WC", 4, 4);
    const nlohmann::json& in = jsonField(j, "intrinsics", "scene");
    s.intrinsics.fx = jsonField(in, "fx", "intrinsics").get<double>();
    s.intrinsics.fy = jsonField(in, "fy", "intrinsics").get<double>();
    s.intrinsics.cx = jsonField(in, "cx", "intrinsics").get<double>();
    s.intrinsics.cy = jsonField(in, "cy", "intrinsics").get<double>();
    s.intrinsics.width = jsonField(in, "width", "intrinsics").get<int>();
    s.intrinsics.height = jsonField(in, "height", "intrinsics").get<int>();
    std::vector<std::string> distinct;
    for (const auto& st : j.value("structures", nlohmann::json::array())) {
      const std::string name = st.get<std::string>();
      if (std::find(distinct.begin(), distinct.end(), name) == distinct.end()) {
        distinct.push_back(name);
      }
    }
    for (std::size_t i = 0; i < distinct.size(); ++i) s.category += (i ? "," : "") + distinct[i];
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": " + e.what());
  }
  std::string why;
  if (!s.intrinsics.isValid(&why)) throw InputError(path + ": intrinsics: " + why);
  throwInputErrorUnless(!s.scene_W.objects.empty(), path + ": the scene has no objects");
  return s;
}

}  // namespace

TrialScene loadTrialScene(const std::string& json_path) {
  return trialSceneFromJson(readJson(json_path), json_path);
}

std::vector<TrialScene> loadTrialScenes(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  throwInputErrorUnless(fs::is_directory(dir, ec), dir + ": not a directory");
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json") {
      paths.push_back(entry.path().string());
    }
  }
  throwInputErrorUnless(!ec, dir + ": cannot list (" + ec.message() + ")");
  std::sort(paths.begin(), paths.end());
  std::vector<TrialScene> scenes;
  for (const std::string& p : paths) {
    const nlohmann::json j = readJson(p);
    if (isTrialScene(j)) scenes.push_back(trialSceneFromJson(j, p));
  }
  throwInputErrorUnless(!scenes.empty(), dir + ": no " + std::string(kSceneFormat) +
                                             " scene (NAME.json of cairn synth)");
  return scenes;
}

}  // namespace cairn::eval
