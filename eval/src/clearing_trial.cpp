#include "cairn/eval/clearing_trial.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>

#include "cairn/core/error.h"
#include "cairn/core/json.h"
#include "cairn/core/random.h"
#include "cairn/eval/step_execution.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/eval/segmentation_matching.h"
#include "cairn/pipeline/pipeline.h"
#include "cairn/reasoning/removal_planner.h"
#include "cairn/reasoning/support_edge_model.h"
#include "cairn/reasoning/support_graph.h"

namespace cairn::eval {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

/// Streams of one scene: render noise per step, the random policy per step, the target.
enum Stream : std::uint64_t { kRender = 0, kRandomPolicy = 1, kTarget = 2 };
std::uint64_t streamSeed(std::uint64_t seed, int scene_index, Stream stream, int step = 0) {
  return splitSeed(splitSeed(splitSeed(seed, static_cast<std::uint64_t>(scene_index)), stream),
                   static_cast<std::uint64_t>(step));
}

/// What perception made of one world state. Ids are perceived ids (renderer labels: the true
/// ids; segmenter: segment ids, mapped by `to_true`).
struct Perception {
  bool ok = false;
  std::string problem;
  perception::ProbabilisticScene scene;
  std::map<int, int> to_true;
  std::map<int, double> top;  ///< fitted objects: highest point above the table, m
  double seconds = 0.0;
  /// The objects' points (no raw cloud, no table points): what re-perception compares with.
  perception::PointCloudScene objects;
  int kept = 0, fitted = 0;  ///< fits kept from the previous perception, fits made
  int recompleted = 0;       ///< of the fits made, those completed from the previous memory
  int id = 0;                ///< unique within the scene (a key of the next perception)
  /// The fitter's memory (with reuse_fits): the next perception completes from it an object
  /// whose points did not change but that lies next to a change.
  perception::FitMemory memory;

  int perceivedId(int true_id) const {
    for (const auto& [p, t] : to_true) {
      if (t == true_id) return p;
    }
    return -1;
  }
};

struct TimedGraph {
  reasoning::SupportGraph graph;
  double seconds = 0.0;
};

struct TimedTruth {
  synthetic::RemovalSupportTruth truth;
  double seconds = 0.0;
};

/// A policy's choice of the next step, in perceived ids (the oracle's are true ids).
struct Decision {
  bool refuse = false;
  std::string reason;
  int remove = -1;
  std::vector<int> brace;
  std::vector<int> keep;  ///< braces the plan's next step still holds
  bool claimed_safe = true;
  double risk = 0.0;
  std::vector<int> would_move;  ///< without a brace, as the policy's model says
  double planning_seconds = 0.0;
  std::vector<Decision> rest;  ///< the plan's later steps (planning policies)
  std::vector<int> perceived;  ///< true ids of the objects the policy saw as fitted objects

  /// The decision in true ids (ids without a true object are dropped; `remove` becomes -1).
  Decision mapped(const std::map<int, int>& to_true) const {
    Decision d = *this;
    const auto map = [&](const std::vector<int>& ids) {
      std::vector<int> out;
      for (int id : ids) {
        const auto it = to_true.find(id);
        if (it != to_true.end() && !contains(out, it->second)) out.push_back(it->second);
      }
      return out;
    };
    const auto r = to_true.find(remove);
    d.remove = r == to_true.end() ? -1 : r->second;
    d.brace = map(brace);
    d.brace.erase(std::remove(d.brace.begin(), d.brace.end(), d.remove), d.brace.end());
    std::sort(d.brace.begin(), d.brace.end());
    d.keep = map(keep);
    d.would_move = map(would_move);
    d.rest.clear();
    for (const Decision& x : rest) d.rest.push_back(x.mapped(to_true));
    return d;
  }
};

/// The trial of one scene: caches shared by the policies.
class SceneContext {
 public:
  SceneContext(const TrialScene& scene, int scene_index, const TrialOptions& options)
      : scene_(scene), index_(scene_index), options_(options) {
    stages_ = options.pipeline;
    stages_.load.labels = options.labels;
  }

  static std::string worldKey(const Scene& world) { return toJson(world).dump(); }

  /// The perception of `world` at `step`; with `previous` (the run's last perception) and
  /// reuse_fits, re-perception keeps the fits of the objects that did not change.
  const Perception& perceive(const Scene& world, int step, const Perception* previous) {
    if (!options_.reuse_fits || (previous && !previous->ok)) previous = nullptr;
    const std::string key = std::to_string(step) + "/" +
                            std::to_string(previous ? previous->id : -1) + worldKey(world);
    auto it = perception_.find(key);
    if (it != perception_.end()) return it->second;
    Perception& p = perception_[key];
    p.id = static_cast<int>(perception_.size());
    Rng rng(streamSeed(options_.seed, index_, kRender, step));
    PointCloud cloud =
        synthetic::renderScene(world, scene_.X_WC, scene_.intrinsics, options_.render, rng);
    const auto start = Clock::now();
    perception::PointCloudScene cs;
    try {
      if (options_.labels == perception::LabelScheme::kNone) {
        perception::SceneLoadOptions truth_load;
        truth_load.min_object_points = 0;
        const perception::PointCloudScene truth =
            perception::makeScene(cloud, scene_.name, truth_load);
        cs = pipeline::sceneFromCloud(std::move(cloud), scene_.name, stages_);
        p.to_true = matchSegmentsToGroundTruth(cs.objects, truth.objects);
      } else if (previous) {  // the previous table, when its points still lie on it
        cs = pipeline::sceneFromCloudKeepingTable(std::move(cloud), scene_.name,
                                                  previous->objects.table, stages_,
                                                  options_.reperception);
        for (const perception::ObjectPoints& o : cs.objects) p.to_true[o.id] = o.id;
      } else {
        cs = pipeline::sceneFromCloud(std::move(cloud), scene_.name, stages_);
        for (const perception::ObjectPoints& o : cs.objects) p.to_true[o.id] = o.id;
      }
      if (previous) {
        pipeline::ReperceptionReport report;
        p.scene = pipeline::refit(cs, previous->objects, previous->scene, stages_,
                                  options_.reperception, &report, &previous->memory, &p.memory);
        p.kept = static_cast<int>(report.kept.size());
        p.fitted = static_cast<int>(report.refitted.size());
        p.recompleted = static_cast<int>(report.recompleted.size());
      } else if (options_.reuse_fits) {
        p.scene = pipeline::fitWithMemory(cs, stages_, &p.memory);
        p.fitted = static_cast<int>(cs.objects.size());
      } else {
        p.scene = pipeline::fit(cs, stages_);
        p.fitted = static_cast<int>(cs.objects.size());
      }
    } catch (const InputError& e) {
      p.problem = e.what();
      p.seconds = since(start);
      return p;
    }
    p.seconds = since(start);
    for (const perception::ObjectPoints& o : cs.objects) {
      const auto d =
          std::find_if(p.scene.objects.begin(), p.scene.objects.end(),
                       [&](const perception::ObjectDistribution& x) { return x.id == o.id; });
      if (d == p.scene.objects.end() || !d->fit) continue;
      double top = -1e9;
      for (const Eigen::Vector3f& q : o.points) {
        top = std::max(top, cs.table.height(q.cast<double>()));
      }
      p.top[o.id] = top;
    }
    p.ok = !p.top.empty();
    if (!p.ok) p.problem = "no object could be fitted";
    p.objects.source = cs.source;
    p.objects.table = cs.table;
    p.objects.gravity = cs.gravity;
    p.objects.objects = std::move(cs.objects);
    return p;
  }

  const TimedGraph& graph(const Scene& world, int step, TrialPolicy policy, const Perception& p) {
    const std::string key = std::string(toString(policy)) + std::to_string(step) + worldKey(world);
    auto it = graphs_.find(key);
    if (it != graphs_.end()) return it->second;
    TimedGraph g;
    const auto start = Clock::now();
    if (policy == TrialPolicy::kProb) {
      g.graph = pipeline::graph(p.scene, stages_);
    } else {
      reasoning::SupportAnalysisOptions analysis = stages_.graph.analysis;
      analysis.method = policy == TrialPolicy::kSteq ? reasoning::SupportMethod::kStaticEquilibrium
                                                     : reasoning::SupportMethod::kSupportPolygon;
      g.graph = reasoning::deterministicSupportGraph(p.scene, analysis);
    }
    g.seconds = since(start);
    return graphs_[key] = std::move(g);
  }

  const TimedTruth& truth(const Scene& world) {
    const std::string key = worldKey(world);
    auto it = truths_.find(key);
    if (it != truths_.end()) return it->second;
    TimedTruth t;
    const auto start = Clock::now();
    t.truth = synthetic::supportByRemoval(world, options_.physics);
    t.seconds = since(start);
    return truths_[key] = std::move(t);
  }

  /// The oracle's step: the planner on the true support edges of `world`.
  Decision oracle(const Scene& world, const reasoning::RemovalTask& task, int hands) {
    const TimedTruth& t = truth(world);
    const auto start = Clock::now();
    reasoning::SampleSupport sample;
    std::vector<int> ids;
    for (const SceneObject& o : world.objects) ids.push_back(o.id);
    for (const auto& [a, b] : t.truth.direct) {
      if (a == kTableId) continue;
      sample.edges.push_back({a, b});
      const int ia = world.indexOf(a), ib = world.indexOf(b);
      if (world.table.height(world.objects[ib].primitive.center()) >
          world.table.height(world.objects[ia].primitive.center())) {
        sample.rests_on.push_back({a, b});
      }
    }
    const reasoning::SupportEdgeModel model(ids, {sample});
    reasoning::RemovalPlannerOptions planner = stages_.plan;
    planner.hands = hands;
    Decision d = fromPlan(reasoning::planRemoval(model, task, planner));
    d.planning_seconds = t.seconds + since(start);
    return d;
  }

  Decision planned(const reasoning::SupportGraph& graph, const reasoning::RemovalTask& task,
                   int hands) const {
    reasoning::RemovalPlannerOptions planner = stages_.plan;
    planner.hands = hands;
    return fromPlan(reasoning::planRemoval(graph, task, planner));
  }

  const TrialOptions& options() const { return options_; }
  int index() const { return index_; }

 private:
  /// The plan's first step, with the rest of the plan in `rest` (to follow while holding).
  static Decision fromPlan(const reasoning::RemovalPlan& plan) {
    if (plan.steps.empty()) {
      Decision d;
      d.refuse = true;
      d.reason = "the planner found nothing to do";
      return d;
    }
    std::vector<Decision> steps;
    for (std::size_t k = 0; k < plan.steps.size(); ++k) {
      const reasoning::RemovalStep& s = plan.steps[k];
      Decision d;
      d.remove = s.remove;
      d.brace = s.brace;
      d.claimed_safe = s.safe;
      d.risk = s.risk;
      d.reason = s.reason;
      d.would_move = s.would_move;
      d.refuse = !s.safe;
      // Braces the plan still holds after this step: into the next step, or to the end.
      for (int b : s.brace) {
        const bool kept = k + 1 < plan.steps.size() ? b == plan.steps[k + 1].remove ||
                                                          contains(plan.steps[k + 1].brace, b)
                                                    : contains(plan.held_at_end, b);
        if (kept) d.keep.push_back(b);
      }
      steps.push_back(std::move(d));
    }
    Decision first = steps.front();
    first.rest.assign(steps.begin() + 1, steps.end());
    return first;
  }

  const TrialScene& scene_;
  int index_;
  const TrialOptions& options_;
  pipeline::PipelineOptions stages_;
  std::map<std::string, Perception> perception_;
  std::map<std::string, TimedGraph> graphs_;
  std::map<std::string, TimedTruth> truths_;
};

/// The cause of object m's motion when r was removed (see the header); `d` in true ids.
std::string causeOf(int m, int r, const synthetic::RemovalSupportTruth& truth, TrialPolicy policy,
                    const Decision& d, const StepOutcome& outcome) {
  if (contains(outcome.disturbed_on_release, m)) return "release";
  const bool truly_moves =
      std::binary_search(truth.lost_state.begin(), truth.lost_state.end(), std::make_pair(r, m));
  if (!truly_moves) return "physics";
  if (!contains(d.perceived, m)) return "not perceived";
  if (!plans(policy)) return "no reasoning";
  if (!contains(d.would_move, m)) return "missed edge";
  if (d.risk > 0.0) return "risk bound";
  return "wrong edge";
}

/// The policy's next step in true ids (perceives and plans).
Decision decide(SceneContext& ctx, const Scene& world, int k, const PolicyRun& run, int target,
                const Perception& p) {
  const TrialOptions& options = ctx.options();
  const reasoning::RemovalTask true_task =
      target >= 0 ? reasoning::RemovalTask::retrieve(target) : reasoning::RemovalTask::clear();
  if (run.policy == TrialPolicy::kOracle) {
    Decision d = ctx.oracle(world, true_task, run.hands);
    for (const SceneObject& o : world.objects) d.perceived.push_back(o.id);
    for (Decision& x : d.rest) x.perceived = d.perceived;
    return d;
  }
  Decision d;
  if (plans(run.policy)) {
    try {
      const TimedGraph& g = ctx.graph(world, k, run.policy, p);
      const auto start = Clock::now();
      const int seen_target = target >= 0 ? p.perceivedId(target) : -1;
      const bool planned_target = seen_target >= 0 && contains(g.graph.objects, seen_target);
      // An unseen target: the policy uncovers it (plans the clear task).
      const reasoning::RemovalTask task = planned_target
                                              ? reasoning::RemovalTask::retrieve(seen_target)
                                              : reasoning::RemovalTask::clear();
      d = ctx.planned(g.graph, task, run.hands);
      d.planning_seconds = g.seconds + since(start);
    } catch (const InputError& e) {
      // The perceived scene cannot be reasoned about (e.g. every sample failed).
      d.refuse = true;
      d.reason = e.what();
    }
  } else {
    const auto start = Clock::now();
    if (run.policy == TrialPolicy::kHeight) {
      d.remove = std::max_element(p.top.begin(), p.top.end(), [](const auto& a, const auto& b) {
                   return a.second < b.second;
                 })->first;
    } else {
      Rng rng(streamSeed(options.seed, ctx.index(), kRandomPolicy, k));
      auto it = p.top.begin();
      std::advance(it, static_cast<long>(rng() % p.top.size()));
      d.remove = it->first;
    }
    d.planning_seconds = since(start);
  }
  const bool refused = d.refuse;
  d = d.mapped(p.to_true);
  for (const auto& [id, top] : p.top) {
    const auto t = p.to_true.find(id);
    if (t != p.to_true.end() && !contains(d.perceived, t->second)) d.perceived.push_back(t->second);
  }
  for (Decision& x : d.rest) x.perceived = d.perceived;
  if (!refused && d.remove < 0) {
    d.refuse = true;
    d.reason = "the chosen segment matches no object";
  }
  return d;
}

SceneRun runPolicy(SceneContext& ctx, const TrialScene& scene, const PolicyRun& run, int target) {
  const TrialOptions& options = ctx.options();
  SceneRun out;
  out.run = run;
  if (options.task == reasoning::RemovalTask::Kind::kRetrieve && target < 0) {
    out.end = "no target";
    return out;
  }
  Scene world = scene.scene_W;
  std::vector<int> held;          // true ids held since the last step
  std::vector<Decision> pending;  // the rest of the plan followed while something is held
  const Perception* last = nullptr;  // the run's last perception (re-perception compares with it)
  const int max_steps =
      options.max_steps > 0 ? options.max_steps : 2 * static_cast<int>(world.objects.size()) + 2;
  for (int k = 0;; ++k) {
    if (world.objects.empty()) {
      out.task_done = options.task == reasoning::RemovalTask::Kind::kClear;
      out.end = out.task_done ? "done" : "target lost";
      return out;
    }
    if (k >= max_steps) {
      out.end = "step limit";
      return out;
    }
    TrialStep step;
    step.index = k;
    Decision d;
    // While a hand holds an object the robot goes on with its plan (the planner does not know
    // about holds); otherwise it perceives and plans again.
    const bool follow = !held.empty() && !pending.empty() &&
                        world.indexOf(pending.front().remove) >= 0 &&
                        std::all_of(pending.front().brace.begin(), pending.front().brace.end(),
                                    [&](int b) { return world.indexOf(b) >= 0; });
    if (follow) {
      d = pending.front();
      pending.erase(pending.begin());
    } else {
      const Perception& p = ctx.perceive(world, k, last);
      last = &p;
      step.perception_seconds = p.seconds;
      step.kept_fits = p.kept;
      step.fitted = p.fitted;
      step.recompleted_fits = p.recompleted;
      if (!p.ok) {
        out.end = "nothing perceived (" + p.problem + ")";
        return out;
      }
      d = decide(ctx, world, k, run, target, p);
      pending = d.rest;
    }
    step.planning_seconds = d.planning_seconds;
    step.reason = d.reason;
    step.claimed_safe = d.claimed_safe;
    step.risk = d.risk;
    if (d.refuse) {
      step.refused = true;
      if (run.policy != TrialPolicy::kOracle) {
        const Decision o = ctx.oracle(world,
                                      target >= 0 ? reasoning::RemovalTask::retrieve(target)
                                                  : reasoning::RemovalTask::clear(),
                                      run.hands);
        step.over_cautious = !o.refuse;
      }
      out.steps.push_back(step);
      out.end = "refused";
      return out;
    }
    step.remove = d.remove;
    step.brace = d.brace;
    StepCommand command;
    command.held = held;
    command.remove = step.remove;
    command.brace = step.brace;
    for (int b : d.keep) {
      if (contains(step.brace, b)) command.keep.push_back(b);
    }
    const StepOutcome outcome = executeStep(world, command, options.physics, options.removal);
    held = outcome.held;
    step.disturbed = outcome.disturbed;
    step.fell_off = outcome.fell_off;
    if (step.collapse()) {
      const synthetic::RemovalSupportTruth& truth = ctx.truth(world).truth;
      for (int m : step.disturbed) {
        step.causes.push_back(causeOf(m, step.remove, truth, run.policy, d, outcome));
      }
    }
    out.steps.push_back(step);
    world = outcome.after;
    if (target >= 0) {
      if (step.remove == target) {
        out.task_done = true;
        out.end = "done";
        return out;
      }
      if (world.indexOf(target) < 0) {
        out.end = "target lost";
        return out;
      }
    }
  }
}

}  // namespace

bool TrialOptions::isValid(std::string* why) const {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  std::string reason;
  if (!pipeline.isValid(&reason)) return fail(reason);
  if (!render.isValid(&reason)) return fail("render options: " + reason);
  if (!physics.isValid(&reason)) return fail("physics options: " + reason);
  if (!removal.isValid(&reason)) return fail("removal motion: " + reason);
  if (labels == perception::LabelScheme::kPlain)
    return fail("labels: mosd (renderer) or none (segmenter)");
  if (max_steps < 0) return fail("max_steps must be >= 0");
  return true;
}

int SceneRun::collapses() const {
  return static_cast<int>(
      std::count_if(steps.begin(), steps.end(), [](const TrialStep& s) { return s.collapse(); }));
}
int SceneRun::removals() const {
  return static_cast<int>(
      std::count_if(steps.begin(), steps.end(), [](const TrialStep& s) { return !s.refused; }));
}
int SceneRun::braces() const {
  int n = 0;
  for (const TrialStep& s : steps) n += static_cast<int>(s.brace.size());
  return n;
}
int SceneRun::disturbed() const {
  int n = 0;
  for (const TrialStep& s : steps) n += static_cast<int>(s.disturbed.size());
  return n;
}

int drawRetrieveTarget(const TrialScene& scene, const synthetic::PhysicsOptions& physics,
                       std::uint64_t seed) {
  const synthetic::RemovalSupportTruth truth = synthetic::supportByRemoval(scene.scene_W, physics);
  std::set<int> supporters;
  for (const auto& [a, b] : truth.direct) {
    if (a != kTableId) supporters.insert(a);
  }
  if (supporters.empty()) return -1;
  Rng rng(seed);
  auto it = supporters.begin();
  std::advance(it, static_cast<long>(rng() % supporters.size()));
  return *it;
}

SceneTrial runSceneTrial(const TrialScene& scene, int scene_index,
                         const std::vector<PolicyRun>& runs, const TrialOptions& options) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("trial options: " + why);
  SceneTrial out;
  out.name = scene.name;
  out.category = scene.category;
  out.objects = static_cast<int>(scene.scene_W.objects.size());
  if (options.task == reasoning::RemovalTask::Kind::kRetrieve && options.retrieve_target >= 0) {
    throwInputErrorUnless(
        scene.scene_W.indexOf(options.retrieve_target) >= 0,
        scene.name + ": no object " + std::to_string(options.retrieve_target) + " to retrieve");
    out.target = options.retrieve_target;
  } else if (options.task == reasoning::RemovalTask::Kind::kRetrieve) {
    out.target =
        drawRetrieveTarget(scene, options.physics, streamSeed(options.seed, scene_index, kTarget));
  }
  SceneContext ctx(scene, scene_index, options);
  for (const PolicyRun& run : runs) out.runs.push_back(runPolicy(ctx, scene, run, out.target));
  return out;
}

}  // namespace cairn::eval
