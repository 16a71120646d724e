// Re-perception after a removal (cairn/pipeline/reperception.h): a 10-object synthetic clutter
// scene is rendered (Kinect noise), its top object removed in Bullet, and the new cloud
// perceived and planned (a) fresh: split the cloud and fit the table, fit every object, graph,
// plan; (b) re-perceived: split the cloud keeping the previous table (sceneFromCloudKeepingTable),
// keep the fits of the objects whose points did not change and complete those next to a change
// from the fitter's memory of the previous step (refit with the FitMemory of the first fit),
// graph, plan. Per posterior (argument 0: prob, the paper's; 1: prob-rest, the trials'
// default), printed: the medians of both steps' stage times over the iterations, the ratio of
// the steps (goal: (b) <= 40 % of (a)) and of the steps without the load, the objects kept and
// completed from memory, the memory's size, the standing posterior's repair analyses, the share
// of a fresh fit's work spent on the objects that re-perception fits again and on those of them
// it fits from scratch (the floor of its fit); and, for the same results, the largest
// difference of an edge probability between the two graphs next to the largest between the
// fresh perception and 8 of the same world under other sensor noise (Monte Carlo error at
// m = 200: ~0.035 per edge), and the edges of the re-perceived graph whose probability lies
// outside the range of those 8 by more than 0.05 (about 1.5 standard errors at p = 0.2).
// BM_SameResults: the same on a small scene that is stable under noise (the test
// ReperceptionTest's stack), where the two must agree.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "cairn/core/random.h"
#include "cairn/eval/step_execution.h"
#include "cairn/pipeline/pipeline.h"
#include "cairn/pipeline/reperception.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/physics.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_builder.h"
#include "cairn/synthetic/scene_generator.h"

namespace {

using Clock = std::chrono::steady_clock;

double ms(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A world before and after a removal, seen by one camera.
struct Fixture {
  cairn::PointCloud before, after;             // rendered clouds (Kinect noise)
  std::vector<cairn::PointCloud> other_noise;  // `after` under 8 other noise draws
  cairn::perception::PointCloudScene before_scene;
  cairn::perception::ProbabilisticScene fitted_before;  // per posterior: the same fit
  cairn::perception::FitMemory memory_before;           // the fitter's memory of it
};

cairn::pipeline::PipelineOptions stages(bool standing) {
  cairn::pipeline::PipelineOptions s;
  s.fit.threads = 2;
  s.graph.threads = 2;
  s.graph.standing = standing;
  return s;
}

Fixture render(const cairn::Scene& world, int removed, const Eigen::Isometry3d& X_WC,
               const cairn::synthetic::PhysicsOptions& physics) {
  Fixture x;
  const cairn::eval::StepOutcome step =
      cairn::eval::executeStep(world, {{}, removed, {}, {}}, physics);
  const cairn::synthetic::CameraIntrinsics intrinsics;
  cairn::Rng r0(1), r1(2);
  x.before = cairn::synthetic::renderScene(world, X_WC, intrinsics, {}, r0);
  x.after = cairn::synthetic::renderScene(step.after, X_WC, intrinsics, {}, r1);
  for (std::uint64_t k = 0; k < 8; ++k) {
    cairn::Rng r(100 + k);
    x.other_noise.push_back(cairn::synthetic::renderScene(step.after, X_WC, intrinsics, {}, r));
  }
  const auto s = stages(false);
  x.before_scene = cairn::pipeline::sceneFromCloud(x.before, "before", s);
  x.fitted_before = cairn::pipeline::fitWithMemory(x.before_scene, s, &x.memory_before);
  return x;
}

// The 10-object clutter scene; its highest object comes off (nothing rests on it).
const Fixture& clutter() {
  static const Fixture f = [] {
    cairn::synthetic::SceneGeneratorOptions gen;
    gen.min_objects = gen.max_objects = 10;
    cairn::Rng rng(18);
    const cairn::synthetic::GeneratedScene g = cairn::synthetic::generateScene(gen, rng);
    const auto top = std::max_element(g.scene_W.objects.begin(), g.scene_W.objects.end(),
                                      [](const cairn::SceneObject& a, const cairn::SceneObject& b) {
                                        return a.primitive.center().z() < b.primitive.center().z();
                                      });
    return render(g.scene_W, top->id, g.X_WC, gen.physics);
  }();
  return f;
}

// A stack of two boxes and a box apart (ReperceptionTest's scene); the stack's top comes off.
const Fixture& stack() {
  static const Fixture f = [] {
    cairn::synthetic::SceneBuilder b;
    const int bottom = b.addBoxOnTable({0.12, 0.12, 0.08}, -0.12, 0.0);
    const int top = b.addBoxOn(bottom, {0.08, 0.08, 0.05});
    b.addBoxOnTable({0.08, 0.10, 0.12}, 0.14, 0.02);
    const cairn::Scene world = cairn::synthetic::settle(b.scene(), {});
    return render(
        world, top,
        cairn::synthetic::lookAt(Eigen::Vector3d(0.0, -0.6, 0.6), Eigen::Vector3d(0.0, 0.0, 0.05)),
        {});
  }();
  return f;
}

// The edges of `g` whose probability lies outside [min, max] of `others` by more than `margin`.
double outsideRange(const cairn::reasoning::SupportGraph& g,
                    const std::vector<cairn::reasoning::SupportGraph>& others, double margin) {
  std::vector<std::pair<int, int>> edges;
  for (const auto& e : g.edges) edges.emplace_back(e.supporter, e.supported);
  for (const auto& o : others)
    for (const auto& e : o.edges) edges.emplace_back(e.supporter, e.supported);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  int outside = 0;
  for (const auto& [a, b] : edges) {
    double lo = 1.0, hi = 0.0;
    for (const auto& o : others) {
      lo = std::min(lo, o.probability(a, b));
      hi = std::max(hi, o.probability(a, b));
    }
    const double p = g.probability(a, b);
    outside += p < lo - margin || p > hi + margin ? 1 : 0;
  }
  return outside;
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

// One fresh and one re-perceived step of `f` per iteration; the medians as counters.
void measure(benchmark::State& state, const Fixture& f, bool standing) {
  const cairn::pipeline::PipelineOptions s = stages(standing);
  std::vector<double> f_load, f_fit, f_rest, r_load, r_fit, r_rest;
  cairn::reasoning::SupportGraph g_reuse_last;
  double diff = 0, kept = 0, recompleted = 0, memory_kb = 0, table_kept = 0, objects = 0,
         f_repairs = 0, r_repairs = 0;
  for (auto _ : state) {
    cairn::PointCloud cloud = f.after;
    auto t0 = Clock::now();
    const cairn::perception::PointCloudScene fresh_scene =
        cairn::pipeline::sceneFromCloud(std::move(cloud), "after", s);
    f_load.push_back(ms(t0));
    t0 = Clock::now();
    const cairn::perception::ProbabilisticScene fresh = cairn::pipeline::fit(fresh_scene, s);
    f_fit.push_back(ms(t0));
    t0 = Clock::now();
    const cairn::reasoning::SupportGraph g_fresh = cairn::pipeline::graph(fresh, s);
    benchmark::DoNotOptimize(
        cairn::pipeline::plan(g_fresh, cairn::reasoning::RemovalTask::clear(), s).steps.data());
    f_rest.push_back(ms(t0));

    cloud = f.after;
    bool kept_table = false;
    t0 = Clock::now();
    const cairn::perception::PointCloudScene scene = cairn::pipeline::sceneFromCloudKeepingTable(
        std::move(cloud), "after", f.before_scene.table, s, {}, &kept_table);
    r_load.push_back(ms(t0));
    t0 = Clock::now();
    cairn::pipeline::ReperceptionReport report;
    cairn::perception::FitMemory memory;  // kept for the next step, as the trials keep it
    const cairn::perception::ProbabilisticScene reused = cairn::pipeline::refit(
        scene, f.before_scene, f.fitted_before, s, {}, &report, &f.memory_before, &memory);
    r_fit.push_back(ms(t0));
    t0 = Clock::now();
    const cairn::reasoning::SupportGraph g_reuse = cairn::pipeline::graph(reused, s);
    benchmark::DoNotOptimize(
        cairn::pipeline::plan(g_reuse, cairn::reasoning::RemovalTask::clear(), s).steps.data());
    r_rest.push_back(ms(t0));

    kept = static_cast<double>(report.kept.size());
    recompleted = static_cast<double>(report.recompleted.size());
    memory_kb = static_cast<double>(memory.bytes()) / 1024.0;
    table_kept = kept_table ? 1.0 : 0.0;
    objects = static_cast<double>(scene.objects.size());
    diff = largestDifference(g_fresh, g_reuse);
    g_reuse_last = g_reuse;
    f_repairs = g_fresh.repair_analyses;
    r_repairs = g_reuse.repair_analyses;
  }
  const double fresh_step = median(f_load) + median(f_fit) + median(f_rest);
  const double reuse_step = median(r_load) + median(r_fit) + median(r_rest);
  const double fresh_no_load = median(f_fit) + median(f_rest);
  const double reuse_no_load = median(r_fit) + median(r_rest);
  state.counters["objects"] = objects;
  state.counters["kept"] = kept;
  state.counters["recompleted"] = recompleted;
  state.counters["memory_kB"] = memory_kb;
  state.counters["table_kept"] = table_kept;
  state.counters["fresh_load_ms"] = median(f_load);
  state.counters["fresh_fit_ms"] = median(f_fit);
  state.counters["fresh_graph_plan_ms"] = median(f_rest);
  state.counters["reuse_load_ms"] = median(r_load);
  state.counters["reuse_fit_ms"] = median(r_fit);
  state.counters["reuse_graph_plan_ms"] = median(r_rest);
  state.counters["fresh_step_ms"] = fresh_step;
  state.counters["reuse_step_ms"] = reuse_step;
  state.counters["reuse_vs_fresh_step"] = fresh_step > 0 ? reuse_step / fresh_step : 0.0;
  state.counters["reuse_vs_fresh_no_load"] =
      fresh_no_load > 0 ? reuse_no_load / fresh_no_load : 0.0;
  if (standing) {
    state.counters["fresh_repairs"] = f_repairs;
    state.counters["reuse_repairs"] = r_repairs;
  }
  state.counters["max_edge_dp"] = diff;
  // The floor of the refit: the share of a fresh fit's work (CPU time summed over the objects)
  // that went to the objects re-perception fits again, and to those of them it fits from
  // scratch (not completed from the memory).
  cairn::perception::FitSummary summary;
  const cairn::perception::PointCloudScene fresh_scene =
      cairn::pipeline::sceneFromCloud(f.after, "after", s);
  const cairn::perception::ProbabilisticScene fresh =
      cairn::pipeline::fit(fresh_scene, s, &summary);
  cairn::pipeline::ReperceptionReport report;
  cairn::pipeline::refit(fresh_scene, f.before_scene, f.fitted_before, s, {}, &report,
                         &f.memory_before);
  double all_s = 0.0, refit_s = 0.0, scratch_s = 0.0;
  for (const cairn::perception::ObjectFitSummary& o : summary.objects) {
    all_s += o.seconds;
    if (std::binary_search(report.refitted.begin(), report.refitted.end(), o.id)) {
      refit_s += o.seconds;
      if (!std::binary_search(report.recompleted.begin(), report.recompleted.end(), o.id))
        scratch_s += o.seconds;
    }
  }
  state.counters["scratch_share_of_fit_work"] = all_s > 0 ? scratch_s / all_s : 0.0;
  state.counters["refitted_share_of_fit_work"] = all_s > 0 ? refit_s / all_s : 0.0;
  // For scale: the same world seen with other sensor noise, perceived fresh.
  const cairn::reasoning::SupportGraph g_fresh = cairn::pipeline::graph(fresh, s);
  std::vector<cairn::reasoning::SupportGraph> g_noise;
  for (const cairn::PointCloud& c : f.other_noise) {
    g_noise.push_back(cairn::pipeline::graph(
        cairn::pipeline::fit(cairn::pipeline::sceneFromCloud(c, "after", s), s), s));
  }
  double noise_dp = 0.0;  // the fresh perception against the 8 under other noise
  for (const cairn::reasoning::SupportGraph& g : g_noise)
    noise_dp = std::max(noise_dp, largestDifference(g_fresh, g));
  state.counters["noise_max_edge_dp"] = noise_dp;
  state.counters["edges_outside_noise_range"] = outsideRange(g_reuse_last, g_noise, 0.05);
  if (standing) state.counters["noise_repairs"] = g_noise.front().repair_analyses;
}

void BM_StepPerception(benchmark::State& state) { measure(state, clutter(), state.range(0) != 0); }
BENCHMARK(BM_StepPerception)
    ->ArgName("prob_rest")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);

void BM_SameResults(benchmark::State& state) { measure(state, stack(), state.range(0) != 0); }
BENCHMARK(BM_SameResults)
    ->ArgName("prob_rest")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
