// Support analysis speed: one deterministic analysis (steq, steq-sp) and the probabilistic
// support graph against the number of objects (2-32) and samples m (10-1000), on synthetic
// clutter; and one 16-object mOSD complex scene end to end (load -> fit -> graph) with the time
// per stage. Goal: 16 objects, m = 1000 in <= 150 ms on 2 cores. BM_MosdGraphPosteriors: the
// graph stage of the paper's posterior against the standing-scene one on the same scene.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <string>

#include "cairn/pipeline/pipeline.h"
#include "cairn/reasoning/support_analysis.h"
#include "cairn/reasoning/support_graph.h"

namespace {

using cairn::Box;
using cairn::Cylinder;
using cairn::Scene;
using cairn::Sphere;
using Eigen::Vector3d;

// Synthetic clutter of n objects on a table (z up): bases on a grid 16 cm apart (1 cm gaps, so
// neighbours touch within delta), alternating boxes and standing cylinders; every second object
// sits on a base: a small box, a lying cylinder, a sphere or a board bridging to the next base.
Scene clutter(int n) {
  Scene s;
  s.table.normal = Vector3d::UnitZ();
  s.table.offset = 0.0;
  s.table.hull = {{-1, -1, 0}, {2, -1, 0}, {2, 1, 0}, {-1, 1, 0}};
  s.gravity = cairn::defaultGravity();
  const int columns = 4;
  for (int k = 0; k < n; ++k) {
    const int cell = k / 2;
    const Vector3d base(0.16 * (cell % columns), 0.16 * (cell / columns), 0.0);
    const int id = k + 2;
    if (k % 2 == 0) {
      if (cell % 2 == 0) {
        Box b;
        b.center = base + Vector3d(0, 0, 0.05);
        b.size = Vector3d(0.152, 0.152, 0.1);
        s.objects.push_back({id, b});
      } else {
        Cylinder c;
        c.center = base + Vector3d(0, 0, 0.05);
        c.axis = Vector3d::UnitZ();
        c.radius = 0.075;
        c.height = 0.1;
        s.objects.push_back({id, c});
      }
      continue;
    }
    switch (cell % 4) {
      case 0: {
        Box b;
        b.center = base + Vector3d(0.01, -0.01, 0.14);
        b.size = Vector3d(0.08, 0.06, 0.08);
        s.objects.push_back({id, b});
        break;
      }
      case 1: {
        Cylinder c;
        c.center = base + Vector3d(0, 0, 0.13);
        c.axis = Vector3d(1, 1, 0).normalized();
        c.radius = 0.03;
        c.height = 0.1;
        s.objects.push_back({id, c});
        break;
      }
      case 2: {
        Sphere sp;
        sp.center = base + Vector3d(0, 0.01, 0.14);
        sp.radius = 0.04;
        s.objects.push_back({id, sp});
        break;
      }
      default: {
        Box b;  // a board towards the next cell (it rests on this base and the next one)
        b.center = base + Vector3d(0.08, 0, 0.11);
        b.size = Vector3d(0.26, 0.08, 0.02);
        s.objects.push_back({id, b});
        break;
      }
    }
  }
  return s;
}

// Gaussians around the clutter: 3 mm on centres, 2 mm on sizes, 0.01 on rotations / axes.
cairn::perception::ProbabilisticScene uncertain(const Scene& scene) {
  cairn::perception::ProbabilisticScene p;
  p.table = scene.table;
  p.gravity = scene.gravity;
  for (const auto& o : scene.objects) {
    const cairn::PrimitiveType type = o.primitive.type();
    const int n = cairn::stateDimension(type);
    cairn::perception::TypeGaussian g;
    g.type = type;
    g.mean = o.primitive.state();
    Eigen::VectorXd sd = Eigen::VectorXd::Constant(n, 0.002);
    sd.head<3>().setConstant(0.003);
    if (type != cairn::PrimitiveType::kSphere) sd.segment<3>(3).setConstant(0.01);
    if (type == cairn::PrimitiveType::kBox) sd[6] = 0.01;
    g.covariance = sd.cwiseAbs2().asDiagonal();
    g.hypotheses = 100;
    g.effective_samples = 50;
    std::array<double, cairn::kPrimitiveTypeCount> prob{0, 0, 0};
    prob[static_cast<int>(type)] = 1.0;
    std::array<std::optional<cairn::perception::TypeGaussian>, cairn::kPrimitiveTypeCount> gs;
    gs[static_cast<int>(type)] = g;
    cairn::perception::ObjectDistribution od;
    od.id = o.id;
    od.point_count = 1000;
    od.fit = true;
    od.distribution = cairn::perception::PrimitiveDistribution(prob, gs);
    od.best = o.primitive;
    p.objects.push_back(od);
  }
  return p;
}

/// One deterministic analysis (range(0): 0 steq, 1 steq-sp) of range(1) objects.
void BM_Deterministic(benchmark::State& state) {
  const Scene scene = clutter(static_cast<int>(state.range(1)));
  cairn::reasoning::SupportAnalysisOptions options;
  options.method = state.range(0) == 0 ? cairn::reasoning::SupportMethod::kStaticEquilibrium
                                       : cairn::reasoning::SupportMethod::kSupportPolygon;
  // One analysis as a single run does it: repeating the same scene would let every LP be
  // decided by its own basis from the previous iteration (EquilibriumOptions::reuse_bases).
  options.equilibrium.reuse_bases = false;
  int lps = 0;
  size_t edges = 0, contacts = 0;
  for (auto _ : state) {
    const cairn::reasoning::SupportRelation r = cairn::reasoning::analyzeSupport(scene, options);
    lps = r.lp_solved;
    edges = r.edges.size();
    contacts = r.contacts.size();
    benchmark::DoNotOptimize(r.edges.data());
  }
  state.SetLabel(toString(options.method));
  state.counters["contacts"] = static_cast<double>(contacts);
  state.counters["edges"] = static_cast<double>(edges);
  state.counters["lps"] = lps;
}
BENCHMARK(BM_Deterministic)
    ->ArgsProduct({{0, 1}, {2, 4, 8, 16, 32}})
    ->Unit(benchmark::kMicrosecond);

/// The probabilistic graph of range(0) objects with m = range(1) samples on 2 threads.
void BM_SupportGraph(benchmark::State& state) {
  const cairn::perception::ProbabilisticScene p =
      uncertain(clutter(static_cast<int>(state.range(0))));
  cairn::reasoning::SupportGraphOptions options;
  options.samples = static_cast<int>(state.range(1));
  options.threads = 2;
  size_t edges = 0;
  for (auto _ : state) {
    const cairn::reasoning::SupportGraph g = cairn::reasoning::estimateSupportGraph(p, options);
    edges = g.edges.size();
    benchmark::DoNotOptimize(g.edges.data());
  }
  state.counters["edges"] = static_cast<double>(edges);
  // Wall time per sample (both threads working).
  state.counters["us_per_sample"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * options.samples,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SupportGraph)
    ->ArgsProduct({{2, 4, 8, 16, 32}, {10, 100, 1000}})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

double millisecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// CPU time of the whole process (all threads), ms. On a shared machine wall time depends on the
// other load; CPU time / threads is what an idle machine of that many cores would take for the
// parallel stages.
double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

/// mOSD test57 (16 objects, complex scene) end to end: load, fit, graph (m = 1000), with the
/// wall and CPU time of each stage on 2 threads. The timed iterations follow one untimed pass,
/// as in a component that has processed a scene before (the process keeps freed memory,
/// core/process_memory.h); cold_*_ms are that first pass's wall times.
void BM_MosdEndToEnd(benchmark::State& state) {
  const std::string path = std::string(CAIRN_SHARED_DIR) + "/datasets/mosd/test/test57.pcd";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("dataset not found: " + path).c_str());
    return;
  }
  cairn::pipeline::PipelineOptions stages;
  stages.fit.threads = 2;
  stages.graph.samples = static_cast<int>(state.range(0));
  stages.graph.threads = 2;
  double load_ms = 0, fit_ms = 0, graph_ms = 0;
  double load_cpu = 0, fit_cpu = 0, graph_cpu = 0;
  size_t objects = 0;
  {
    auto t0 = std::chrono::steady_clock::now();
    const cairn::perception::PointCloudScene scene = cairn::pipeline::loadCloud(path, stages);
    state.counters["cold_load_ms"] = millisecondsSince(t0);
    t0 = std::chrono::steady_clock::now();
    const cairn::perception::ProbabilisticScene p = cairn::pipeline::fit(scene, stages);
    state.counters["cold_fit_ms"] = millisecondsSince(t0);
    t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(cairn::pipeline::graph(p, stages).edges.data());
    state.counters["cold_graph_ms"] = millisecondsSince(t0);
  }
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    double c0 = processCpuMs();
    const cairn::perception::PointCloudScene scene = cairn::pipeline::loadCloud(path, stages);
    load_ms += millisecondsSince(t0);
    load_cpu += processCpuMs() - c0;
    t0 = std::chrono::steady_clock::now();
    c0 = processCpuMs();
    const cairn::perception::ProbabilisticScene p = cairn::pipeline::fit(scene, stages);
    fit_ms += millisecondsSince(t0);
    fit_cpu += processCpuMs() - c0;
    t0 = std::chrono::steady_clock::now();
    c0 = processCpuMs();
    const cairn::reasoning::SupportGraph g = cairn::pipeline::graph(p, stages);
    graph_ms += millisecondsSince(t0);
    graph_cpu += processCpuMs() - c0;
    objects = g.objects.size();
    benchmark::DoNotOptimize(g.edges.data());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["objects"] = static_cast<double>(objects);
  state.counters["load_ms"] = load_ms / n;
  state.counters["fit_ms"] = fit_ms / n;
  state.counters["graph_ms"] = graph_ms / n;
  state.counters["load_cpu_ms"] = load_cpu / n;
  state.counters["fit_cpu_ms"] = fit_cpu / n;
  state.counters["graph_cpu_ms"] = graph_cpu / n;
}
BENCHMARK(BM_MosdEndToEnd)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(3);

/// The support graph stage on mOSD test57 (m = 1000, 2 threads): the paper's posterior (prob,
/// today's algorithm) and the standing-scene posterior (prob-rest) alternated in each iteration
/// on the same fitted scene, with their wall and CPU times and the ratio rest / paper (goal
/// <= 1.5). prob-rest's draws and acceptance are reported too, and prob-rest with other
/// settings: the fit error prior 0.05 ("robust_"), the analysis budget max_analyses = 2
/// ("budget_"), and rejecting whole draws (max_redraw_rounds = 0, "whole_"), as it was before
/// the per-object redraws.
void BM_MosdGraphPosteriors(benchmark::State& state) {
  const std::string path = std::string(CAIRN_SHARED_DIR) + "/datasets/mosd/test/test57.pcd";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("dataset not found: " + path).c_str());
    return;
  }
  cairn::perception::FitterOptions fit;
  fit.threads = 2;
  const cairn::perception::ProbabilisticScene p = cairn::perception::fitScene(
      cairn::perception::loadScene(path, cairn::perception::SceneLoadOptions{}), fit);
  cairn::reasoning::SupportGraphOptions paper;
  paper.samples = static_cast<int>(state.range(0));
  paper.threads = 2;
  paper.standing = false;
  cairn::reasoning::SupportGraphOptions rest = paper;
  rest.standing = true;
  // prob-rest by rejecting whole draws (no redraws, the algorithm before issue 19's second
  // round), for the before / after comparison in the same run.
  cairn::reasoning::SupportGraphOptions whole = rest;
  whole.max_redraw_rounds = 0;
  cairn::reasoning::SupportGraphOptions robust = rest;
  robust.fit_error_prior = 0.05;
  cairn::reasoning::SupportGraphOptions budget = rest;
  budget.max_analyses = 2.0;
  // Untimed first pass of each (as BM_MosdEndToEnd: the process has run the stage before).
  benchmark::DoNotOptimize(cairn::reasoning::estimateSupportGraph(p, paper).edges.data());
  benchmark::DoNotOptimize(cairn::reasoning::estimateSupportGraph(p, rest).edges.data());
  benchmark::DoNotOptimize(cairn::reasoning::estimateSupportGraph(p, whole).edges.data());
  benchmark::DoNotOptimize(cairn::reasoning::estimateSupportGraph(p, robust).edges.data());
  benchmark::DoNotOptimize(cairn::reasoning::estimateSupportGraph(p, budget).edges.data());
  double paper_ms = 0, rest_ms = 0, paper_cpu = 0, rest_cpu = 0, whole_ms = 0, whole_cpu = 0;
  double robust_ms = 0, robust_cpu = 0, budget_ms = 0, budget_cpu = 0;
  int robust_stood = 0, robust_conditioned = 0, budget_stood = 0, budget_conditioned = 0;
  // One timed graph: its wall and CPU milliseconds added to *ms, *cpu.
  auto timed = [&p](const cairn::reasoning::SupportGraphOptions& o, double* ms, double* cpu) {
    const auto t = std::chrono::steady_clock::now();
    const double c = processCpuMs();
    cairn::reasoning::SupportGraph g = cairn::reasoning::estimateSupportGraph(p, o);
    *ms += millisecondsSince(t);
    *cpu += processCpuMs() - c;
    benchmark::DoNotOptimize(g.edges.data());
    return g;
  };
  int drawn = 0, stood = 0, stood_as_drawn = 0, repair_analyses = 0, conditioned = 0,
      whole_conditioned = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    double c0 = processCpuMs();
    benchmark::DoNotOptimize(cairn::reasoning::estimateSupportGraph(p, paper).edges.data());
    paper_ms += millisecondsSince(t0);
    paper_cpu += processCpuMs() - c0;
    t0 = std::chrono::steady_clock::now();
    c0 = processCpuMs();
    const cairn::reasoning::SupportGraph g = cairn::reasoning::estimateSupportGraph(p, rest);
    rest_ms += millisecondsSince(t0);
    rest_cpu += processCpuMs() - c0;
    drawn = g.drawn;
    stood = g.stood;
    stood_as_drawn = g.stood_as_drawn;
    repair_analyses = g.repair_analyses;
    conditioned = g.conditioned ? 1 : 0;
    benchmark::DoNotOptimize(g.edges.data());
    t0 = std::chrono::steady_clock::now();
    c0 = processCpuMs();
    const cairn::reasoning::SupportGraph w = cairn::reasoning::estimateSupportGraph(p, whole);
    whole_ms += millisecondsSince(t0);
    whole_cpu += processCpuMs() - c0;
    whole_conditioned = w.conditioned ? 1 : 0;
    benchmark::DoNotOptimize(w.edges.data());
    const cairn::reasoning::SupportGraph b = timed(robust, &robust_ms, &robust_cpu);
    robust_stood = b.stood;
    robust_conditioned = b.conditioned ? 1 : 0;
    const cairn::reasoning::SupportGraph u = timed(budget, &budget_ms, &budget_cpu);
    budget_stood = u.stood;
    budget_conditioned = u.conditioned ? 1 : 0;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["paper_ms"] = paper_ms / n;
  state.counters["rest_ms"] = rest_ms / n;
  state.counters["paper_cpu_ms"] = paper_cpu / n;
  state.counters["rest_cpu_ms"] = rest_cpu / n;
  state.counters["ratio_wall"] = rest_ms / paper_ms;
  state.counters["ratio_cpu"] = rest_cpu / paper_cpu;
  state.counters["drawn"] = drawn;
  state.counters["stood"] = stood;
  state.counters["stood_as_drawn"] = stood_as_drawn;
  state.counters["repair_analyses"] = repair_analyses;
  state.counters["conditioned"] = conditioned;
  state.counters["whole_ms"] = whole_ms / n;
  state.counters["whole_ratio_wall"] = whole_ms / paper_ms;
  state.counters["whole_ratio_cpu"] = whole_cpu / paper_cpu;
  state.counters["whole_conditioned"] = whole_conditioned;
  state.counters["robust_ms"] = robust_ms / n;
  state.counters["robust_ratio_wall"] = robust_ms / paper_ms;
  state.counters["robust_ratio_cpu"] = robust_cpu / paper_cpu;
  state.counters["robust_stood"] = robust_stood;
  state.counters["robust_conditioned"] = robust_conditioned;
  state.counters["budget_ms"] = budget_ms / n;
  state.counters["budget_ratio_wall"] = budget_ms / paper_ms;
  state.counters["budget_ratio_cpu"] = budget_cpu / paper_cpu;
  state.counters["budget_stood"] = budget_stood;
  state.counters["budget_conditioned"] = budget_conditioned;
}
BENCHMARK(BM_MosdGraphPosteriors)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
