// Re-perception after a removal (cairn/pipeline/reperception.h): a 10-object synthetic clutter
// scene is rendered (Kinect noise), its top object removed in Bullet, and the new cloud
// perceived and planned (a) fresh: fit every object, graph, plan; (b) reusing the fits of the
// objects whose points did not change, then graph and plan. Printed: both times, their ratio
// (goal: (b) <= 40 % of a fresh perception), the objects kept, and the largest difference of an
// edge probability between the two graphs, next to the one between two fresh perceptions of the
// same world under different sensor noise (Monte Carlo error at m = 200: ~0.035 per edge).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "cairn/core/random.h"
#include "cairn/eval/step_execution.h"
#include "cairn/pipeline/pipeline.h"
#include "cairn/pipeline/reperception.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_generator.h"

namespace {

using Clock = std::chrono::steady_clock;

double ms(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct Fixture {
  cairn::pipeline::PipelineOptions stages;
  cairn::perception::PointCloudScene before, after, after_other_noise;
  cairn::perception::ProbabilisticScene fitted_before;
  int removed = -1;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.stages.fit.threads = 2;
    x.stages.graph.threads = 2;
    cairn::synthetic::SceneGeneratorOptions gen;
    gen.min_objects = gen.max_objects = 10;
    cairn::Rng rng(18);
    const cairn::synthetic::GeneratedScene g = cairn::synthetic::generateScene(gen, rng);
    // The highest object comes off (nothing rests on it).
    const auto top = std::max_element(g.scene_W.objects.begin(), g.scene_W.objects.end(),
                                      [](const cairn::SceneObject& a, const cairn::SceneObject& b) {
                                        return a.primitive.center().z() < b.primitive.center().z();
                                      });
    x.removed = top->id;
    const cairn::eval::StepOutcome step =
        cairn::eval::executeStep(g.scene_W, {{}, x.removed, {}, {}}, gen.physics);
    const cairn::synthetic::CameraIntrinsics intrinsics;
    cairn::Rng r0(1), r1(2), r2(3);
    x.before = cairn::pipeline::sceneFromCloud(
        cairn::synthetic::renderScene(g.scene_W, g.X_WC, intrinsics, {}, r0), "before", x.stages);
    x.after = cairn::pipeline::sceneFromCloud(
        cairn::synthetic::renderScene(step.after, g.X_WC, intrinsics, {}, r1), "after", x.stages);
    x.after_other_noise = cairn::pipeline::sceneFromCloud(
        cairn::synthetic::renderScene(step.after, g.X_WC, intrinsics, {}, r2), "after", x.stages);
    x.fitted_before = cairn::pipeline::fit(x.before, x.stages);
    return x;
  }();
  return f;
}

double largestDifference(const cairn::reasoning::SupportGraph& a,
                         const cairn::reasoning::SupportGraph& b) {
  double d = 0.0;
  for (const auto& e : a.edges)
    d = std::max(d, std::abs(e.probability - b.probability(e.supporter, e.supported)));
  for (const auto& e : b.edges)
    d = std::max(d, std::abs(e.probability - a.probability(e.supporter, e.supported)));
  return d;
}

void BM_StepPerception(benchmark::State& state) {
  const Fixture& f = fixture();
  double fresh_ms = 0, reuse_ms = 0, fresh_fit_ms = 0, reuse_fit_ms = 0, diff = 0;
  std::size_t kept = 0, objects = 0;
  for (auto _ : state) {
    auto t0 = Clock::now();
    const cairn::perception::ProbabilisticScene fresh = cairn::pipeline::fit(f.after, f.stages);
    fresh_fit_ms += ms(t0);
    const cairn::reasoning::SupportGraph g_fresh = cairn::pipeline::graph(fresh, f.stages);
    benchmark::DoNotOptimize(
        cairn::pipeline::plan(g_fresh, cairn::reasoning::RemovalTask::clear(), f.stages)
            .steps.data());
    fresh_ms += ms(t0);

    t0 = Clock::now();
    cairn::pipeline::ReperceptionReport report;
    const cairn::perception::ProbabilisticScene reused =
        cairn::pipeline::refit(f.after, f.before, f.fitted_before, f.stages, {}, &report);
    reuse_fit_ms += ms(t0);
    const cairn::reasoning::SupportGraph g_reuse = cairn::pipeline::graph(reused, f.stages);
    benchmark::DoNotOptimize(
        cairn::pipeline::plan(g_reuse, cairn::reasoning::RemovalTask::clear(), f.stages)
            .steps.data());
    reuse_ms += ms(t0);
    kept = report.kept.size();
    objects = f.after.objects.size();
    diff = largestDifference(g_fresh, g_reuse);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["objects"] = static_cast<double>(objects);
  state.counters["kept"] = static_cast<double>(kept);
  state.counters["fresh_fit_ms"] = fresh_fit_ms / n;
  state.counters["reuse_fit_ms"] = reuse_fit_ms / n;
  state.counters["fresh_step_ms"] = fresh_ms / n;
  state.counters["reuse_step_ms"] = reuse_ms / n;
  state.counters["reuse_vs_fresh_fit"] = fresh_fit_ms > 0 ? reuse_ms / fresh_fit_ms : 0.0;
  state.counters["reuse_vs_fresh_step"] = fresh_ms > 0 ? reuse_ms / fresh_ms : 0.0;
  state.counters["max_edge_dp"] = diff;
  // For scale: the same world seen with other sensor noise, perceived fresh.
  const cairn::reasoning::SupportGraph g_fresh =
      cairn::pipeline::graph(cairn::pipeline::fit(f.after, f.stages), f.stages);
  const cairn::reasoning::SupportGraph g_noise =
      cairn::pipeline::graph(cairn::pipeline::fit(f.after_other_noise, f.stages), f.stages);
  state.counters["noise_max_edge_dp"] = largestDifference(g_fresh, g_noise);
}
BENCHMARK(BM_StepPerception)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
