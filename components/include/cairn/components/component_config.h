#pragma once
/// @file
/// The JSON config file of the components (cairn-perception, cairn-reasoning, cairn-planner,
/// cairn bringup).
/// One file serves all; each component reads "dds" and its own section. Every field is optional.
/// ```
/// {
///   "dds": { see dds_settings.h },
///   "perception": {
///     "input": {"pcd": "scene.pcd"} | {"directory": "scenes/", "loop": false}
///              | {"topic": "rt/camera/points", "silence_timeout_s": 5},
///     "rate_hz": 0,                 // files per second (0: a single file once)
///     "labels": "mosd",             // label scheme: mosd | plain | none
///     "gravity": [0, 9.81, 0],      // optional, frame C; default: from the table normal
///     "first_sequence": 0,          // 0: start time in microseconds since the epoch
///     "fitter": {"iterations": 300, "beta": 0.05, "inlier_threshold": 0.008,
///                "scoring_points": 500, "min_points": 30, "seed": 1, "threads": 0},
///     "support": {"samples": 200, "seed": 1, "method": "steq-sp", "threads": 0,
///                 "standing": true},
///     "stats_period_s": 30
///   },
///   "reasoning": {
///     "task": {"kind": "clear"} | {"kind": "retrieve", "target": 3} | null,
///     "model": "support-edges" | "equilibrium",
///     "planner": {"hands": 2, "epsilon": 0.1, "exact_max_objects": 10,
///                 "best_first_budget": 60000, "max_brace_candidates": 8},
///     "stats_period_s": 30
///   },
///   "planner": {
///     "motion_planner": "RRTConnect", "seed": 1, "iteration_budget": 20000,
///     "time_budget_s": 2, "sigma": 2, "lift_height": 0.1, "max_planned_candidates": 6,
///     "stats_period_s": 30
///   },
///   "markers": {"enabled": true, "frame": "camera", "table_frame_id": "cairn_table"}
/// }
/// ```
/// Relative paths are resolved against the config file's directory.

#include <nlohmann/json.hpp>
#include <string>

#include "cairn/components/perception_component.h"
#include "cairn/components/planner_component.h"
#include "cairn/components/reasoning_component.h"

namespace cairn::components {

/// The parsed config file.
struct ComponentConfig {
  dds::DdsSettings dds;
  PerceptionComponentOptions perception;  ///< its `dds` is the file's
  ReasoningComponentOptions reasoning;    ///< its `dds` is the file's
  PlannerComponentOptions planner;        ///< its `dds` is the file's
};

/// Parses a config document. Sections may be absent; the perception input is left unset (a
/// PCD file with an empty path) when the file names none — callers fill it from the command
/// line. Relative paths are resolved against `base_dir`.
/// @throws InputError naming the field when a field has the wrong type or an invalid value.
ComponentConfig componentConfigFromJson(const nlohmann::json& j, const std::string& base_dir = {});

/// Reads and parses the file `path` (JSON). @throws InputError naming the file on failure.
ComponentConfig readComponentConfig(const std::string& path);

}  // namespace cairn::components
