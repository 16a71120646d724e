#pragma once
/// @file
/// The evaluation as a page (`cairn eval --html`): the scores table, per-category F1 bars, a
/// reliability diagram (predicted P against the observed frequency of true edges, 10 equal-width
/// bins over all candidate pairs), and per scene a thumbnail of its camera view with its missed
/// and false edges, worst scenes first (lowest F1 of "prob", else of the first method; misses
/// and false edges are that method's). One self-contained HTML
/// file, no script library. Scores follow cairn/eval/support_metrics.h.
///
/// The page's status element (id "status") states what it drew: data-methods, data-scenes,
/// data-categories, data-thumbnails.

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cairn/perception/point_cloud_scene.h"
#include "cairn/eval/support_ground_truth.h"
#include "cairn/eval/support_metrics.h"

namespace cairn::report {

/// Collects the scenes of an evaluation, then writes the page.
class EvalPage {
 public:
  /// `methods`: the evaluated methods in table order (at least one); `title` heads the page.
  /// @throws InputError when `methods` is empty.
  EvalPage(std::vector<std::string> methods, std::string title);
  ~EvalPage();
  EvalPage(const EvalPage&) = delete;
  EvalPage& operator=(const EvalPage&) = delete;

  /// Starts the next scene. `cloud` (may be null: no thumbnail) is shown at 1/5 resolution.
  /// @throws InputError as cameraImageOf.
  void addScene(const eval::SceneSupportTruth& truth, const perception::PointCloudScene* cloud);
  /// The hypothesis of `method` for the scene added last.
  /// @throws std::logic_error before the first addScene or for a method not given to the
  ///         constructor.
  void addResult(const std::string& method, const reasoning::SupportProbabilities& hypothesis);
  /// Number of scenes added.
  int scenes() const;
  /// The page.
  std::string html() const;

 private:
  struct Data;
  std::unique_ptr<Data> d_;
};

}  // namespace cairn::report
