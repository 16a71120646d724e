// Grasp planning time: per removal step and for a whole 16-object schedule. Goal: a 16-object
// schedule <= 1 s.
//
// Scenes (the planner tests' hand-built scenes, tests/planner/planner_scenes.h, objects inflated
// by 4-5 mm): grid16 — 16 boxes, cylinders and spheres on a 4 x 4 grid 13 cm apart, cleared in id
// order (one grasp and one lift per step, no braces); walled — one object behind a wall that
// blocks the straight way (OMPL needed); bracing — the paper's Fig. 5 (brace by the other hand,
// grasp, lift, release); and a generated 16-object table top (the synthetic generator's settled
// singles, stacks, bridges and leaning planks with extents 2-8 cm so that most fit the 10 cm
// gripper; support graph m = 200, removal plan with braces; both hands reach x_R up to 1.3 m so
// that the whole 1.2 m table is in reach). A step that cannot be planned ends a schedule: the
// counters say how many steps were planned.
//
// Timed: scheduleGrasps (hand assignment, candidates, FCL checks, OMPL queries, shortcutting).
// Counters: per step (mean and max of the step's actions' planning time), actions, OMPL queries,
// queries answered by a straight motion, and whether the schedule is complete. Variants: every
// motion through OMPL (try_straight off) and other OMPL planners.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>

#include "cairn/core/random.h"
#include "cairn/planner/grasp_scheduler.h"
#include "cairn/reasoning/removal_planner.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/synthetic/scene_generator.h"
#include "planner/planner_scenes.h"
#include "reasoning/removal_scenes.h"

namespace cairn::planner {
namespace {

struct Problem {
  PlanningScene scene;
  reasoning::RemovalPlan plan;
  GraspSchedulerOptions options;
};

const Problem& problem(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Problem>> cache;
  auto& p = cache[name];
  if (p) return *p;
  p = std::make_unique<Problem>();
  if (name == "grid16") {
    p->scene = testing::grid16();
    p->plan = testing::clearInOrder(p->scene, p->scene.objectIds());
  } else if (name == "walled") {
    p->scene = testing::walled();
    p->plan = testing::makePlan(p->scene, {testing::step(2), testing::step(3)});
  } else if (name == "bracing") {
    p->scene = testing::bracing();
    p->plan = testing::makePlan(p->scene, {testing::step(3, {2}, 0.02), testing::step(2)});
  } else {  // "generated16"
    synthetic::SceneGeneratorOptions gen;
    gen.min_objects = gen.max_objects = 16;
    gen.max_size = 0.08;
    Rng rng(splitSeed(2020, 16));
    const synthetic::GeneratedScene g = synthetic::generateScene(gen, rng);
    reasoning::SupportGraphOptions options;
    options.samples = 200;
    options.seed = 7;
    const reasoning::SupportGraph graph =
        reasoning::estimateSupportGraph(cairn::testing::nearlyCertain(g.scene_W, 0.002), options);
    p->scene = planningSceneFrom(graph.scene);
    p->plan = reasoning::planRemoval(graph, reasoning::RemovalTask::clear());
    for (HandWorkspace& w : p->options.hands.workspace) w.region_R.max().x() = 1.3;
  }
  return *p;
}

void report(benchmark::State& state, const GraspSchedule& s, const GraspSchedulerStats& st) {
  std::map<int, double> per_step;
  for (const GraspAction& a : s.actions) per_step[a.step] += a.planning_time;
  double sum = 0, worst = 0;
  for (const auto& [step, t] : per_step) {
    sum += t;
    worst = std::max(worst, t);
  }
  state.counters["steps"] = s.steps_total;
  state.counters["steps_planned"] = s.steps_planned;
  state.counters["complete"] = s.complete ? 1 : 0;
  state.counters["actions"] = static_cast<double>(s.actions.size());
  state.counters["step_ms_mean"] = per_step.empty() ? 0 : 1e3 * sum / per_step.size();
  state.counters["step_ms_max"] = 1e3 * worst;
  state.counters["ompl_queries"] = static_cast<double>(st.ompl_queries);
  state.counters["direct"] = static_cast<double>(st.direct_paths);
  state.counters["ompl_failures"] = static_cast<double>(st.ompl_failures);
}

void schedule(benchmark::State& state, const std::string& scene, const std::string& planner,
              bool try_straight) {
  const Problem& p = problem(scene);
  GraspSchedulerOptions o = p.options;
  o.motion.planner = planner;
  o.motion.try_straight = try_straight;
  GraspSchedule s;
  GraspSchedulerStats stats;
  for (auto _ : state) {
    stats = {};
    s = scheduleGrasps(p.scene, p.plan, o, &stats);
    benchmark::DoNotOptimize(s.actions.data());
  }
  report(state, s, stats);
  if (const GraspAction* f = s.firstFailure()) {
    state.SetLabel("step " + std::to_string(f->step + 1) + " " + toString(f->kind) + " " +
                   std::to_string(f->object_id) + ": " + f->reason);
  }
}

void BM_Schedule(benchmark::State& state, std::string scene) {
  schedule(state, scene, "RRTConnect", true);
}
BENCHMARK_CAPTURE(BM_Schedule, grid16, std::string("grid16"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Schedule, generated16, std::string("generated16"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Schedule, walled, std::string("walled"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Schedule, bracing, std::string("bracing"))->Unit(benchmark::kMillisecond);

// Every motion through OMPL: the worst case of the 16-object schedule.
void BM_ScheduleOmplOnly(benchmark::State& state, std::string planner) {
  schedule(state, "grid16", planner, false);
}
BENCHMARK_CAPTURE(BM_ScheduleOmplOnly, RRTConnect, std::string("RRTConnect"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScheduleOmplOnly, KPIECE1, std::string("KPIECE1"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScheduleOmplOnly, BKPIECE1, std::string("BKPIECE1"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScheduleOmplOnly, LBKPIECE1, std::string("LBKPIECE1"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScheduleOmplOnly, EST, std::string("EST"))->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cairn::planner

BENCHMARK_MAIN();
