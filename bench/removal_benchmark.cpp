// Removal planning time against object count (4, 8, 16, 32) with m = 1000 sampled scenes.
//
// Scenes: the synthetic generator's physics-settled table tops (single objects, stacks, bridges,
// leaning planks, top-down planks) with N objects; each object a Gaussian of standard deviation
// 2 mm (metres) / 0.002 (unit quaternion and axis components) around its true state; the
// probabilistic support graph with m = 1000 (steq-sp per sample) is computed once per N (not
// timed). Timed: planRemoval from the graph (building the support-edge model from the graph's
// per-sample edges, grouping, search, step descriptions), for clearing the table and for
// retrieving the object with the most supporters below it. Goal: 16 objects <= 50 ms.
// Also timed, once per N: verifying the clear plan with the equilibrium model (one LP per
// sample and component of every remaining scene), which is what `cairn plan --verify` adds.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>

#include "cairn/core/random.h"
#include "cairn/perception/probabilistic_scene.h"
#include "cairn/reasoning/equilibrium_model.h"
#include "cairn/reasoning/removal_planner.h"
#include "cairn/reasoning/support_edge_model.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/synthetic/scene_generator.h"
#include "reasoning/removal_scenes.h"

namespace cairn {
namespace {

constexpr int kSamples = 1000;

struct Fixture {
  reasoning::SupportGraph graph;
  int target = -1;
};

const Fixture& fixture(int objects) {
  static std::map<int, std::unique_ptr<Fixture>> cache;
  auto& f = cache[objects];
  if (f) return *f;
  f = std::make_unique<Fixture>();
  synthetic::SceneGeneratorOptions gen;
  gen.min_objects = gen.max_objects = objects;
  Rng rng(splitSeed(2020, static_cast<std::uint64_t>(objects)));
  const synthetic::GeneratedScene scene = synthetic::generateScene(gen, rng);
  reasoning::SupportGraphOptions options;
  options.samples = kSamples;
  options.seed = 7;
  f->graph = reasoning::estimateSupportGraph(testing::nearlyCertain(scene.scene_W, 0.002), options);
  // Target: the object with the most (transitive) supporters in the graph's edges.
  std::map<int, int> supporters;
  for (const auto& e : f->graph.edges) {
    if (e.supporter != kTableId && e.probability > 0.5) ++supporters[e.supported];
  }
  int best = 0;
  f->target = f->graph.objects.front();
  for (const auto& [id, n] : supporters) {
    if (n > best) best = n, f->target = id;
  }
  // The lowest object under a stack is harder to retrieve: pick a supporter if any.
  for (const auto& e : f->graph.edges) {
    if (e.supporter != kTableId && e.probability > 0.5 && e.supported == f->target) {
      f->target = e.supporter;
      break;
    }
  }
  return *f;
}

void report(benchmark::State& state, const reasoning::RemovalPlan& plan,
            const reasoning::RemovalPlannerStats& st) {
  state.counters["steps"] = static_cast<double>(plan.steps.size());
  state.counters["complete"] = plan.complete ? 1 : 0;
  state.counters["total_risk"] = plan.totalRisk();
  state.counters["groups"] = st.groups;
  state.counters["largest_group"] = st.largest_group;
  state.counters["expansions"] = static_cast<double>(st.expansions);
  state.counters["evaluations"] = static_cast<double>(st.step_evaluations);
  state.counters["optimal"] = plan.optimal ? 1 : 0;
  int braces = 0;
  for (const auto& s : plan.steps) braces += static_cast<int>(s.brace.size());
  state.counters["braces"] = braces;
}

void BM_PlanClear(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  reasoning::RemovalPlan plan;
  reasoning::RemovalPlannerStats stats;
  for (auto _ : state) {
    plan = reasoning::planRemoval(f.graph, reasoning::RemovalTask::clear(), {}, &stats);
    benchmark::DoNotOptimize(plan.steps.data());
  }
  report(state, plan, stats);
  state.counters["objects"] = static_cast<double>(f.graph.objects.size());
}
BENCHMARK(BM_PlanClear)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);

void BM_PlanRetrieve(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  reasoning::RemovalPlan plan;
  reasoning::RemovalPlannerStats stats;
  for (auto _ : state) {
    plan = reasoning::planRemoval(f.graph, reasoning::RemovalTask::retrieve(f.target), {}, &stats);
    benchmark::DoNotOptimize(plan.steps.data());
  }
  report(state, plan, stats);
  state.counters["target"] = f.target;
}
BENCHMARK(BM_PlanRetrieve)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);

// One-hand clearing: more unsafe states, the phase-2 search (fewest unsafe steps) runs when a
// group has no safe plan.
void BM_PlanClearOneHand(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  reasoning::RemovalPlannerOptions options;
  options.hands = 1;
  reasoning::RemovalPlan plan;
  reasoning::RemovalPlannerStats stats;
  for (auto _ : state) {
    plan = reasoning::planRemoval(f.graph, reasoning::RemovalTask::clear(), options, &stats);
    benchmark::DoNotOptimize(plan.steps.data());
  }
  report(state, plan, stats);
}
BENCHMARK(BM_PlanClearOneHand)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);

// Verification of the clear plan with the equilibrium model (contacts of the 1000 samples, then
// the LPs of every remaining scene), once per N.
void BM_VerifyClearWithEquilibrium(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  const reasoning::RemovalPlan plan =
      reasoning::planRemoval(f.graph, reasoning::RemovalTask::clear());
  reasoning::RemovalVerification v;
  for (auto _ : state) {
    const reasoning::EquilibriumModel model = reasoning::equilibriumModelOf(f.graph);
    v = reasoning::verifyRemovalPlan(plan, model);
    benchmark::DoNotOptimize(v.risk.data());
  }
  double worst = 0.0;
  int differ = 0;
  for (std::size_t k = 0; k < v.risk.size(); ++k) {
    worst = std::max(worst, std::abs(v.risk[k] - plan.steps[k].risk));
    differ += std::abs(v.risk[k] - plan.steps[k].risk) > 1e-9 ? 1 : 0;
  }
  state.counters["steps_differing"] = differ;
  state.counters["max_risk_difference"] = worst;
  state.counters["verified_safe"] = v.all_safe ? 1 : 0;
}
BENCHMARK(BM_VerifyClearWithEquilibrium)
    ->Arg(4)
    ->Arg(8)
    ->Arg(16)
    ->Arg(32)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cairn

BENCHMARK_MAIN();
