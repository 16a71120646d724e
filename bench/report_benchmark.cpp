// The scene report (issue 20): the page of a 16-object mOSD scene (test57), built from its
// fitted scene, support graph and removal plan; and `cairn report`'s whole path without the
// grasp schedule (load -> fit -> graph -> plan -> page). Goal: under 1 s and under 5 MB.
// Prints the page's size (bytes) and its share of the end-to-end time.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/reasoning/removal_planner.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/report/scene_report.h"

namespace {

const std::string kScene = std::string(CAIRN_SHARED_DIR) + "/datasets/mosd/test/test57.pcd";

cairn::report::SceneReportInput reportInput(const std::string& path) {
  cairn::report::SceneReportInput input;
  input.cloud = cairn::perception::loadScene(path, cairn::perception::SceneLoadOptions{});
  const cairn::perception::ProbabilisticScene scene =
      cairn::perception::fitScene(*input.cloud, cairn::perception::FitterOptions{});
  input.graph =
      cairn::reasoning::estimateSupportGraph(scene, cairn::reasoning::SupportGraphOptions{});
  input.plan = cairn::reasoning::planRemoval(input.graph, cairn::reasoning::RemovalTask::clear(),
                                             cairn::reasoning::RemovalPlannerOptions{});
  input.version = "bench";
  return input;
}

void BM_ReportPage(benchmark::State& state) {
  if (!std::filesystem::exists(kScene)) {
    state.SkipWithError(("no " + kScene + " (CAIRN_SHARED_DIR)").c_str());
    return;
  }
  const cairn::report::SceneReportInput input = reportInput(kScene);
  cairn::report::SceneReportSummary summary;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cairn::report::buildSceneReport(input, {}, &summary));
  }
  state.counters["objects"] = summary.objects;
  state.counters["edges"] = summary.edges;
  state.counters["steps"] = summary.steps;
  state.counters["MB"] = static_cast<double>(summary.bytes) / 1e6;
}
BENCHMARK(BM_ReportPage)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

void BM_ReportEndToEnd(benchmark::State& state) {
  if (!std::filesystem::exists(kScene)) {
    state.SkipWithError(("no " + kScene + " (CAIRN_SHARED_DIR)").c_str());
    return;
  }
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string page = cairn::report::buildSceneReport(reportInput(kScene));
    bytes = page.size();
  }
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_ReportEndToEnd)->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
