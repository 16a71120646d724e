#pragma once
/// @file
/// Support-relation ground truth in the format of shared/datasets/mosd/support.json
/// ("support-ground-truth/1"): per scene its category, object ids and direct support edges
/// [A, B] ("A directly supports B"; A may be "table").

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "cairn/core/json.h"

namespace cairn::eval {
using cairn::toJson;  // core's overloads stay visible beside this library's

/// The ground truth of one scene. The table is kTableId (cairn/core/scene.h).
struct SceneSupportTruth {
  std::string name;                          ///< scene name: the file NAME.pcd
  std::string category;                      ///< e.g. "stacked boxes"
  std::vector<int> objects;                  ///< object ids (>= 2)
  std::vector<std::pair<int, int>> support;  ///< direct edges (supporter, supported)
  std::string confidence;                    ///< "certain" or "uncertain"
};

/// All scenes of a ground-truth file, by name.
struct SupportGroundTruth {
  static constexpr const char* kFormat = "support-ground-truth/1";
  std::map<std::string, SceneSupportTruth> scenes;
};

/// @throws InputError naming the scene and field when the document is malformed (unknown
///         object ids in edges, self edges, an edge into the table, wrong format tag).
SupportGroundTruth supportGroundTruthFromJson(const nlohmann::json& j);
nlohmann::json toJson(const SupportGroundTruth& truth);

}  // namespace cairn::eval
