#pragma once
/// @file
/// The scene report: one self-contained HTML page (three.js inlined, no network at view time)
/// that shows what cairn made of a scene:
///  - the camera view: the cloud's pixels coloured by object, each object's most likely primitive
///    outlined and a few sampled primitives faint behind it;
///  - a 3D view (orbit with the mouse, zoom with the wheel) of the downsampled cloud and the
///    primitives, samples switchable;
///  - the support graph: P(A supports B) as edge width and label, 0.2 < P < 0.8 marked uncertain;
///  - per object P(type) and the most likely size, centre and orientation with their spread;
///  - the removal plan and grasp schedule as steps: selecting one highlights the object removed,
///    the braced ones and those at risk in both views and the graph;
///  - a header (scene, method, m, seed, cairn's version) and a status element (id "status") that
///    states what the page drew: data-objects, data-edges, data-steps, data-actions, data-points,
///    data-samples, data-pixels, data-webgl, and for the selected step (data-selected; "#step=K"
///    in the address selects step K, 0-based) the objects marked in the camera view
///    (data-marked) and the graph's nodes marked removed, braced, at risk and gone
///    (data-removed, data-braced, data-at-risk, data-gone).
/// All geometry is in the scene's frame C (camera frame, metres).

#include <cstdint>
#include <optional>
#include <string>

#include "cairn/perception/point_cloud_scene.h"
#include "cairn/planner/grasp_schedule.h"
#include "cairn/reasoning/removal_plan.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/report/three_js.h"

namespace cairn::report {

/// What the report shows. Only `graph` is required.
struct SceneReportInput {
  reasoning::SupportGraph graph;                     ///< with its probabilistic scene
  std::optional<perception::PointCloudScene> cloud;  ///< the cloud (camera and 3D points)
  std::optional<reasoning::RemovalPlan> plan;        ///< steps
  std::optional<planner::GraspSchedule> schedule;  ///< actions per step
  std::string version;                             ///< cairn's version, for the header
  std::string title;                               ///< header title ("" : the scene's source)
};

/// Options of buildSceneReport.
struct SceneReportOptions {
  int outline_samples = 6;      ///< sampled primitives per object drawn faint, >= 0
  std::uint64_t seed = 1;       ///< seed of those samples
  int max_points_3d = 30000;    ///< cloud points in the 3D view (uniformly thinned), >= 0
  std::string three_js_path = kDefaultThreeJsPath;  ///< three.min.js to inline
  /// True when usable; otherwise false with the reason in `*why` (if set).
  bool isValid(std::string* why) const;
};

/// What the page holds, as counted while building it (the page's status must agree).
struct SceneReportSummary {
  int objects = 0;   ///< fitted objects (with an outline)
  int edges = 0;     ///< support edges
  int steps = 0;     ///< removal plan steps
  int actions = 0;   ///< grasp schedule actions
  int points = 0;    ///< cloud points in the 3D view
  int samples = 0;   ///< sampled outlines
  std::size_t bytes = 0;  ///< size of the page
};

/// The HTML page (see the file comment).
/// @throws InputError when the options are invalid, three.js cannot be read (readThreeJs) or the
///         plan / schedule names an object the graph does not have.
std::string buildSceneReport(const SceneReportInput& input, const SceneReportOptions& options = {},
                             SceneReportSummary* summary = nullptr);

}  // namespace cairn::report
