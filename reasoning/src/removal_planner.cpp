#include "cairn/reasoning/removal_planner.h"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <cstdio>
#include <queue>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "cairn/core/error.h"
#include "cairn/core/scene.h"
#include "cairn/reasoning/support_edge_model.h"

namespace cairn::reasoning {
namespace {

int popcount(ObjectMask m) { return static_cast<int>(std::bitset<64>(m).count()); }
int lowest(ObjectMask m) { return __builtin_ctzll(m); }

// Sum of class weights over the set bits of `bits` (words words).
long weightOf(const std::uint64_t* bits, int words, const std::vector<int>& weights) {
  long sum = 0;
  for (int k = 0; k < words; ++k) {
    for (std::uint64_t b = bits[k]; b; b &= b - 1) sum += weights[k * 64 + __builtin_ctzll(b)];
  }
  return sum;
}

// The outcome of one step (S, H) --(r, B)--> (S \ r, B).
struct StepOutcome {
  long risk = 0;           // weighted samples in which something loses its state
  long damage = 0;         // sum over objects of the weighted samples in which it loses its state
  ObjectMask release = 0;  // held objects let go at the start of the step
};

// Per-object details of a step, for the plan's text and lists.
struct StepDetail {
  std::vector<std::pair<int, long>> at_risk;     // (index, weight) with the braces
  std::vector<std::pair<int, long>> would_move;  // (index, weight) without any brace
};

// Evaluates steps on a view (the execution model of removal_plan.h).
class StepEvaluator {
 public:
  explicit StepEvaluator(StabilityView& view)
      : view_(view),
        weights_(view.classWeights()),
        per_object_(static_cast<std::size_t>(64) * ((weights_.size() + 63) / 64), 0) {}

  StabilityView& view() { return view_; }
  const std::vector<int>& weights() const { return weights_; }

  // Risk of removing r from S while B is braced, with H held before the step.
  StepOutcome evaluate(ObjectMask S, ObjectMask H, int r, ObjectMask B, StepDetail* detail) {
    const ObjectMask rb = objectBit(r);
    StepOutcome out;
    const ObjectMask kept = H & (B | rb);
    out.release = H & ~kept;
    const InstabilityMap& before = view_.unstable(S, H);
    const int w = before.words;
    lost_.assign(w, 0);
    touched_ = 0;
    auto accumulate = [&](const InstabilityMap& now, ObjectMask counted) {
      for (ObjectMask mv = now.objects & counted; mv; mv &= mv - 1) {
        const int o = lowest(mv);
        const std::uint64_t* a = now.row(o);
        const std::uint64_t* b = before.row(o);
        for (int k = 0; k < w; ++k) {
          const std::uint64_t l = a[k] & ~(b ? b[k] : 0);
          lost_[k] |= l;
          if (l && !(touched_ & objectBit(o))) {
            std::fill_n(per_object_.begin() + static_cast<std::size_t>(o) * w, w, 0);
            touched_ |= objectBit(o);
          }
          if (l) per_object_[static_cast<std::size_t>(o) * w + k] |= l;
        }
      }
    };
    if (out.release) accumulate(view_.unstable(S, kept), S & ~kept);
    accumulate(view_.unstable(S & ~rb, B), S & ~rb & ~B);
    out.risk = weightOf(lost_.data(), w, weights_);
    if (detail) {
      detail->at_risk.clear();
      detail->would_move.clear();
    }
    for (ObjectMask ts = touched_; ts; ts &= ts - 1) {
      const int o = lowest(ts);
      const long p = weightOf(per_object_.data() + static_cast<std::size_t>(o) * w, w, weights_);
      out.damage += p;
      if (detail && p > 0) detail->at_risk.emplace_back(o, p);
    }
    if (detail) wouldMove(S, H, r, &detail->would_move);
    return out;
  }

  // Weighted samples in which letting go of H (in S) makes an object lose its state.
  long releaseRisk(ObjectMask S, ObjectMask H) {
    if (!H) return 0;
    const InstabilityMap& before = view_.unstable(S, H);
    const InstabilityMap& after = view_.unstable(S, 0);
    const int w = before.words;
    std::vector<std::uint64_t> l(w, 0);
    for (ObjectMask mv = after.objects; mv; mv &= mv - 1) {
      const int o = lowest(mv);
      const std::uint64_t* a = after.row(o);
      const std::uint64_t* b = before.row(o);
      for (int k = 0; k < w; ++k) l[k] |= a[k] & ~(b ? b[k] : 0);
    }
    return weightOf(l.data(), w, weights_);
  }

  // Objects of S \ r that would lose their state if r were removed with nothing held, with the
  // weight of the samples in which they would.
  void wouldMove(ObjectMask S, ObjectMask H, int r, std::vector<std::pair<int, long>>* out) {
    out->clear();
    const InstabilityMap& before = view_.unstable(S, H);
    const InstabilityMap& after = view_.unstable(S & ~objectBit(r), 0);
    const int w = before.words;
    std::vector<std::uint64_t> l(w);
    for (ObjectMask mv = after.objects & ~objectBit(r); mv; mv &= mv - 1) {
      const int o = lowest(mv);
      const std::uint64_t* a = after.row(o);
      const std::uint64_t* b = before.row(o);
      for (int k = 0; k < w; ++k) l[k] = a[k] & ~(b ? b[k] : 0);
      const long p = weightOf(l.data(), w, weights_);
      if (p > 0) out->emplace_back(o, p);
    }
    std::stable_sort(out->begin(), out->end(),
                     [](const auto& x, const auto& y) { return x.second > y.second; });
  }

 private:
  StabilityView& view_;
  std::vector<int> weights_;
  std::vector<std::uint64_t> lost_;
  std::vector<std::uint64_t> per_object_;  // per object lost rows, valid for touched_ objects
  ObjectMask touched_ = 0;
};

// Lexicographic plan cost (see removal_planner.h). Risks are weighted sample counts.
struct Cost {
  int unsafe = 0;
  long unsafe_risk = 0;
  long unsafe_damage = 0;  // expected number of objects moved by the unsafe steps (x m)
  int steps = 0;
  int unsafe_position = 0;  // objects still on the table at the unsafe steps (later = smaller)
  long risk = 0;
  long damage = 0;  // expected number of objects moved (x m)
  int braces = 0;   // braced objects summed over the steps (prefer the second hand idle)
};

struct Choice {
  int remove = -1;
  ObjectMask brace = 0;
};

struct GroupResult {
  std::vector<Choice> steps;
  bool complete = false;  // goal reached with every step safe
  bool optimal = true;
  bool budget_exhausted = false;
  ObjectMask held_at_end = 0;
};

struct StateKey {
  ObjectMask S, H;
  bool operator==(const StateKey& o) const { return S == o.S && H == o.H; }
};
struct StateHash {
  std::size_t operator()(const StateKey& k) const {
    std::uint64_t h =
        k.S * 0x9E3779B97F4A7C15ull ^ (k.H + 0x7F4A7C159E3779B9ull) * 0xC2B2AE3D27D4EB4Full;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
};

class GroupPlanner {
 public:
  GroupPlanner(StabilityView& view, ObjectMask group, int target, int hands, long safe_limit,
               const RemovalPlannerOptions& options, std::vector<ObjectMask> resting_on,
               RemovalPlannerStats* stats)
      : eval_(view),
        resting_on_(std::move(resting_on)),
        group_(group),
        target_(target),
        hands_(hands),
        safe_limit_(safe_limit),
        options_(options),
        stats_(stats) {}

  GroupResult plan() {
    const bool exact = popcount(group_) <= options_.exact_max_objects;
    budget_ = exact ? -1 : options_.best_first_budget;
    GroupResult result;
    // Phase 1: safe steps only.
    SearchOutcome first = search(/*allow_unsafe=*/false);
    if (first.goal >= 0) {
      result.steps = path(first.goal);
      result.complete = true;
      result.optimal = true;
    } else if (first.budget_exhausted) {
      result.budget_exhausted = true;
      result.optimal = false;
      result.steps = greedyFrom(first.best_open, /*allow_unsafe_first=*/false);
    } else {
      // No safe plan exists: fewest / least risky unsafe steps, cut after the first one.
      SearchOutcome second = search(/*allow_unsafe=*/true);
      std::vector<Choice> steps;
      if (second.goal >= 0) {
        steps = path(second.goal);
      } else {
        result.budget_exhausted = true;
        result.optimal = false;
        steps = greedyFrom(second.best_open, /*allow_unsafe_first=*/true);
      }
      result.steps = steps;
    }
    // Cut after the first unsafe step; decide completeness.
    ObjectMask S = group_, H = 0;
    std::vector<Choice> kept;
    bool all_safe = true;
    for (const Choice& c : result.steps) {
      const StepOutcome o = eval_.evaluate(S, H, c.remove, c.brace, nullptr);
      kept.push_back(c);
      S &= ~objectBit(c.remove);
      H = c.brace;
      if (o.risk > safe_limit_) {
        all_safe = false;
        break;
      }
    }
    result.steps = kept;
    result.held_at_end = H;
    result.complete = all_safe && isGoal(S);
    return result;
  }

 private:
  struct Node {
    ObjectMask S, H;
    int parent;
    Choice choice;
    Cost g;
  };
  struct SearchOutcome {
    int goal = -1;
    int best_open = 0;
    bool budget_exhausted = false;
  };
  using Key = std::tuple<int, long, long, int, int, long, long, int, int, long>;  // priority()

  bool isGoal(ObjectMask S) const { return target_ < 0 ? S == 0 : !(S & objectBit(target_)); }
  int heuristic(ObjectMask S) const {
    return target_ < 0 ? popcount(S) : ((S & objectBit(target_)) ? 1 : 0);
  }
  Key priority(const Node& n, long seq) const {
    return Key{n.g.unsafe,          n.g.unsafe_risk,
               n.g.unsafe_damage,   n.g.steps + heuristic(n.S),
               n.g.unsafe_position, n.g.risk,
               n.g.damage,          n.g.braces,
               -n.g.steps,          seq};
  }
  static bool better(const Cost& a, const Cost& b) {
    return std::tie(a.unsafe, a.unsafe_risk, a.unsafe_damage, a.steps, a.unsafe_position, a.risk,
                    a.damage, a.braces) < std::tie(b.unsafe, b.unsafe_risk, b.unsafe_damage,
                                                   b.steps, b.unsafe_position, b.risk, b.damage,
                                                   b.braces);
  }

  // Successors of (S, H): every removal with no brace, and with braces when that has risk.
  template <typename F>
  void successors(ObjectMask S, ObjectMask H, F&& visit) {
    std::vector<std::pair<int, long>> movers;
    for (ObjectMask rs = S; rs; rs &= rs - 1) {
      const int r = lowest(rs);
      if (budget_ == 0) return;
      const StepOutcome bare = evaluateCounted(S, H, r, 0);
      visit(Choice{r, 0}, bare);
      if (bare.risk == 0 || hands_ < 2) continue;
      // Brace candidates: objects that would move without a brace, then those already held.
      eval_.wouldMove(S, H, r, &movers);
      std::vector<int> pool;
      const ObjectMask excluded = options_.allow_carrying ? 0 : resting_on_[r];
      for (const auto& [o, p] : movers) {
        (void)p;
        if (!(excluded & objectBit(o))) pool.push_back(o);
      }
      for (ObjectMask hs = H & ~objectBit(r) & ~excluded; hs; hs &= hs - 1) {
        if (std::find(pool.begin(), pool.end(), lowest(hs)) == pool.end()) {
          pool.push_back(lowest(hs));
        }
      }
      if (static_cast<int>(pool.size()) > options_.max_brace_candidates) {
        pool.resize(options_.max_brace_candidates);
      }
      std::sort(pool.begin(), pool.end());
      const int max_brace = std::min<int>(hands_ - 1, static_cast<int>(pool.size()));
      // Subsets of pool with 1..max_brace elements, in increasing size then lexicographic order.
      std::vector<int> pick;
      for (int size = 1; size <= max_brace; ++size) {
        pick.resize(size);
        for (int i = 0; i < size; ++i) pick[i] = i;
        while (true) {
          ObjectMask B = 0;
          for (int i : pick) B |= objectBit(pool[i]);
          if (budget_ == 0) return;
          visit(Choice{r, B}, evaluateCounted(S, H, r, B));
          int i = size - 1;
          while (i >= 0 && pick[i] == static_cast<int>(pool.size()) - size + i) --i;
          if (i < 0) break;
          ++pick[i];
          for (int j = i + 1; j < size; ++j) pick[j] = pick[j - 1] + 1;
        }
      }
    }
  }

  StepOutcome evaluateCounted(ObjectMask S, ObjectMask H, int r, ObjectMask B) {
    if (budget_ > 0) --budget_;
    if (stats_) ++stats_->step_evaluations;
    return eval_.evaluate(S, H, r, B, nullptr);
  }

  SearchOutcome search(bool allow_unsafe) {
    nodes_.clear();
    std::unordered_map<StateKey, Cost, StateHash> best;
    std::unordered_map<StateKey, bool, StateHash> closed;
    using Entry = std::pair<Key, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    long seq = 0;
    nodes_.push_back(Node{group_, 0, -1, Choice{}, Cost{}});
    best[{group_, 0}] = Cost{};
    open.push({priority(nodes_[0], seq++), 0});
    SearchOutcome out;
    while (!open.empty()) {
      const int id = open.top().second;
      open.pop();
      const Node node = nodes_[id];
      const StateKey key{node.S, node.H};
      if (closed.count(key)) continue;
      closed[key] = true;
      if (isGoal(node.S)) {
        out.goal = id;
        return out;
      }
      if (budget_ == 0) {
        out.budget_exhausted = true;
        out.best_open = id;
        return out;
      }
      if (stats_) ++stats_->expansions;
      const int objects_left = popcount(node.S);
      successors(node.S, node.H, [&](const Choice& c, const StepOutcome& o) {
        const bool safe = o.risk <= safe_limit_;
        if (!safe && !allow_unsafe) return;
        Node child{node.S & ~objectBit(c.remove), c.brace, id, c, node.g};
        child.g.steps += 1;
        child.g.risk += o.risk;
        child.g.damage += o.damage;
        child.g.braces += popcount(c.brace);
        if (!safe) {
          child.g.unsafe += 1;
          child.g.unsafe_risk += o.risk;
          child.g.unsafe_damage += o.damage;
          child.g.unsafe_position += objects_left;
        }
        const StateKey ck{child.S, child.H};
        if (closed.count(ck)) return;
        auto it = best.find(ck);
        if (it != best.end() && !better(child.g, it->second)) return;
        best[ck] = child.g;
        nodes_.push_back(child);
        open.push({priority(child, seq++), static_cast<int>(nodes_.size()) - 1});
      });
      if (budget_ == 0 && !open.empty()) {
        out.budget_exhausted = true;
        out.best_open = open.top().second;
        return out;
      }
    }
    return out;  // exhausted: no goal reachable under these rules
  }

  std::vector<Choice> path(int id) const {
    std::vector<Choice> steps;
    for (; nodes_[id].parent >= 0; id = nodes_[id].parent) steps.push_back(nodes_[id].choice);
    std::reverse(steps.begin(), steps.end());
    return steps;
  }

  // Completes the plan from node `id` greedily: the least risky safe step (the least risky step
  // when none is safe, after which the plan is cut).
  std::vector<Choice> greedyFrom(int id, bool allow_unsafe_first) {
    (void)allow_unsafe_first;
    std::vector<Choice> steps = path(id);
    ObjectMask S = nodes_[id].S, H = nodes_[id].H;
    budget_ = -1;  // the completion itself is not budgeted (at most |S| expansions)
    while (!isGoal(S)) {
      Choice best_choice;
      long best_risk = -1, best_damage = 0;
      successors(S, H, [&](const Choice& c, const StepOutcome& o) {
        if (best_risk < 0 || std::tie(o.risk, o.damage) < std::tie(best_risk, best_damage)) {
          best_risk = o.risk;
          best_damage = o.damage;
          best_choice = c;
        }
      });
      if (best_risk < 0) break;
      steps.push_back(best_choice);
      S &= ~objectBit(best_choice.remove);
      H = best_choice.brace;
      if (best_risk > safe_limit_) break;
    }
    return steps;
  }

  StepEvaluator eval_;
  std::vector<ObjectMask> resting_on_;
  ObjectMask group_;
  int target_;
  int hands_;
  long safe_limit_;
  const RemovalPlannerOptions& options_;
  RemovalPlannerStats* stats_;
  long budget_ = -1;  // remaining step evaluations, -1 unlimited
  std::vector<Node> nodes_;
};

std::string formatP(long weight, int m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", static_cast<double>(weight) / m);
  return buf;
}

std::string idList(const std::vector<int>& ids) {
  std::ostringstream s;
  for (std::size_t i = 0; i < ids.size(); ++i) s << (i ? ", " : "") << ids[i];
  return s.str();
}

std::string moverList(const std::vector<std::pair<int, long>>& movers,
                      const std::vector<int>& object_ids, int m) {
  std::ostringstream s;
  for (std::size_t i = 0; i < movers.size(); ++i) {
    s << (i ? ", " : "") << object_ids[movers[i].first] << " (p " << formatP(movers[i].second, m)
      << ")";
  }
  return s.str();
}

std::vector<int> idsOf(ObjectMask mask, const std::vector<int>& object_ids) {
  std::vector<int> out;
  for (; mask; mask &= mask - 1) out.push_back(object_ids[lowest(mask)]);
  return out;
}

// Fills a plan step with its lists and reason.
RemovalStep describeStep(StepEvaluator& eval, ObjectMask S, ObjectMask H, const Choice& c,
                         long safe_limit, double epsilon, const std::vector<int>& object_ids, int m,
                         bool no_safe_alternative) {
  StepDetail detail;
  const StepOutcome o = eval.evaluate(S, H, c.remove, c.brace, &detail);
  RemovalStep step;
  step.remove = object_ids[c.remove];
  step.brace = idsOf(c.brace, object_ids);
  step.release = idsOf(o.release, object_ids);
  step.risk = static_cast<double>(o.risk) / m;
  step.safe = o.risk <= safe_limit;
  std::stable_sort(detail.at_risk.begin(), detail.at_risk.end(),
                   [](const auto& x, const auto& y) { return x.second > y.second; });
  for (const auto& [i, p] : detail.at_risk) {
    step.at_risk.push_back(object_ids[i]);
    step.at_risk_probability.push_back(static_cast<double>(p) / m);
  }
  for (const auto& [i, p] : detail.would_move) {
    step.would_move.push_back(object_ids[i]);
    step.would_move_probability.push_back(static_cast<double>(p) / m);
  }
  std::ostringstream why;
  if (!step.safe) {
    why << "UNSAFE (risk " << formatP(o.risk, m) << " > epsilon " << epsilon << "): "
        << (no_safe_alternative ? "no safe step exists here; this is the least risky way on. "
                                : "");
    why << "may move: " << moverList(detail.at_risk, object_ids, m);
    if (!step.brace.empty()) why << " even with " << idList(step.brace) << " braced";
  } else if (!step.brace.empty()) {
    why << "brace " << idList(step.brace) << ": without a brace "
        << (detail.would_move.empty() ? std::string("nothing")
                                      : moverList(detail.would_move, object_ids, m))
        << " would move; braced, risk " << formatP(o.risk, m);
    if (!detail.at_risk.empty())
      why << " (may move: " << moverList(detail.at_risk, object_ids, m) << ")";
  } else if (detail.at_risk.empty()) {
    why << "nothing left on the table depends on it";
  } else {
    why << "may move: " << moverList(detail.at_risk, object_ids, m) << " (within epsilon "
        << epsilon << ")";
  }
  if (!step.release.empty()) {
    why << "; first lets go of " << idList(step.release) << " (held since an earlier step)";
  }
  step.reason = why.str();
  return step;
}

}  // namespace

bool RemovalPlannerOptions::isValid(std::string* why) const {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  if (hands < 1) return fail("hands must be >= 1 (one hand removes, the others may brace)");
  if (!(epsilon >= 0.0 && epsilon <= 1.0)) return fail("epsilon must be in [0, 1]");
  if (exact_max_objects < 1 || exact_max_objects > kMaxStabilityObjects) {
    return fail("exact_max_objects must be in [1, 64]");
  }
  if (best_first_budget < 1) return fail("best_first_budget must be >= 1");
  if (max_brace_candidates < 1) return fail("max_brace_candidates must be >= 1");
  return true;
}

RemovalPlan planRemoval(const StabilityModel& model, const RemovalTask& task,
                        const RemovalPlannerOptions& options, RemovalPlannerStats* stats) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("removal planner options: " + why);
  const std::vector<int>& ids = model.objectIds();
  const int m = model.sampleCount();
  throwInputErrorUnless(m > 0, "removal planner: the model has no samples");
  int target = -1;
  if (task.kind == RemovalTask::Kind::kRetrieve) {
    throwInputErrorUnless(task.target != kTableId,
                          "removal planner: the table (id 1) cannot be retrieved");
    target = model.indexOf(task.target);
    throwInputErrorUnless(target >= 0, "removal planner: unknown target object " +
                                           std::to_string(task.target) + " (the scene has " +
                                           idList(ids) + ")");
  }
  RemovalPlannerStats local;
  RemovalPlannerStats& st = stats ? *stats : local;
  st = RemovalPlannerStats{};

  RemovalPlan plan;
  plan.task = task;
  plan.objects = ids;
  plan.epsilon = options.epsilon;
  plan.hands = options.hands;
  plan.samples = m;
  plan.model = model.name();
  const long safe_limit = static_cast<long>(std::floor(options.epsilon * m + 1e-9));

  struct Planned {
    ObjectMask group;
    GroupResult result;
    std::vector<RemovalStep> steps;
    double release_risk = 0.0;
  };
  std::vector<Planned> planned;
  bool any_best_first = false;
  const std::vector<ObjectMask> resting_on = model.restingOn();
  for (ObjectMask group : model.independentGroups()) {
    if (target >= 0 && !(group & objectBit(target))) continue;
    ++st.groups;
    st.largest_group = std::max(st.largest_group, popcount(group));
    any_best_first |= popcount(group) > options.exact_max_objects;
    std::unique_ptr<StabilityView> view = model.view(group);
    GroupPlanner gp(*view, group, target, options.hands, safe_limit, options, resting_on, &st);
    Planned p{group, gp.plan(), {}};
    // Describe the steps (evaluated on the same view, so cached).
    StepEvaluator eval(*view);
    ObjectMask S = group, H = 0;
    for (const Choice& c : p.result.steps) {
      p.steps.push_back(describeStep(eval, S, H, c, safe_limit, options.epsilon, ids, m,
                                     !p.result.complete && p.result.optimal));
      S &= ~objectBit(c.remove);
      H = c.brace;
    }
    p.release_risk = static_cast<double>(eval.releaseRisk(S, H)) / m;
    st.budget_exhausted |= p.result.budget_exhausted;
    planned.push_back(std::move(p));
  }

  // Complete groups first (in order), then the incomplete group whose unsafe step is least risky.
  plan.complete = true;
  plan.optimal = !st.budget_exhausted;
  plan.search = any_best_first ? "best-first" : "exact";
  int stuck = -1;
  for (std::size_t i = 0; i < planned.size(); ++i) {
    const Planned& p = planned[i];
    if (p.result.complete) {
      plan.steps.insert(plan.steps.end(), p.steps.begin(), p.steps.end());
      continue;
    }
    plan.complete = false;
    auto unsafeRisk = [](const Planned& q) { return q.steps.empty() ? 2.0 : q.steps.back().risk; };
    if (stuck < 0 || unsafeRisk(p) < unsafeRisk(planned[stuck])) stuck = static_cast<int>(i);
  }
  if (stuck >= 0) {
    const Planned& p = planned[stuck];
    plan.steps.insert(plan.steps.end(), p.steps.begin(), p.steps.end());
    plan.held_at_end = idsOf(p.result.held_at_end, ids);
    plan.release_risk = p.release_risk;
  } else if (!planned.empty()) {
    plan.held_at_end = idsOf(planned.back().result.held_at_end, ids);
    plan.release_risk = planned.back().release_risk;
  }
  return plan;
}

RemovalPlan planRemoval(const SupportGraph& graph, const RemovalTask& task,
                        const RemovalPlannerOptions& options, RemovalPlannerStats* stats) {
  if (task.kind == RemovalTask::Kind::kRetrieve) {
    throwInputErrorUnless(task.target != kTableId,
                          "removal planner: the table (id 1) cannot be retrieved");
    throwInputErrorUnless(
        std::find(graph.objects.begin(), graph.objects.end(), task.target) != graph.objects.end(),
        "removal planner: unknown target object " + std::to_string(task.target) +
            " (the scene has " + idList(graph.objects) + ")");
  }
  const SupportEdgeModel model = supportEdgeModelOf(graph);
  RemovalPlan plan = planRemoval(model, task, options, stats);
  plan.seed = graph.seed;
  return plan;
}

RemovalVerification verifyRemovalPlan(const RemovalPlan& plan, const StabilityModel& model) {
  const int m = model.sampleCount();
  throwInputErrorUnless(m > 0, "plan verification: the model has no samples");
  const ObjectMask all = model.allObjects();
  std::unique_ptr<StabilityView> view = model.view(all);
  StepEvaluator eval(*view);
  const std::vector<int>& ids = model.objectIds();
  RemovalVerification out;
  ObjectMask S = all, H = 0;
  double epsilon = plan.epsilon;
  out.all_safe = true;
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const RemovalStep& step = plan.steps[k];
    const std::string where = "plan step " + std::to_string(k);
    const int r = model.indexOf(step.remove);
    throwInputErrorUnless(r >= 0, where + " removes unknown object " + std::to_string(step.remove));
    throwInputErrorUnless(S & objectBit(r), where + " removes object " +
                                                std::to_string(step.remove) +
                                                ", which is no longer on the table");
    throwInputErrorUnless(static_cast<int>(step.brace.size()) <= plan.hands - 1,
                          where + " braces more objects than hands - 1");
    ObjectMask B = 0;
    for (int id : step.brace) {
      const int b = model.indexOf(id);
      throwInputErrorUnless(b >= 0 && b != r && (S & objectBit(b)),
                            where + " braces object " + std::to_string(id) +
                                ", which is not on the table (or is the removed one)");
      B |= objectBit(b);
    }
    StepDetail detail;
    const StepOutcome o = eval.evaluate(S, H, r, B, &detail);
    out.risk.push_back(static_cast<double>(o.risk) / m);
    std::vector<int> at_risk;
    for (const auto& [i, p] : detail.at_risk) {
      (void)p;
      at_risk.push_back(ids[i]);
    }
    out.at_risk.push_back(at_risk);
    out.release.push_back(idsOf(o.release, ids));
    if (o.risk > static_cast<long>(std::floor(epsilon * m + 1e-9))) out.all_safe = false;
    S &= ~objectBit(r);
    H = B;
  }
  if (plan.task.kind == RemovalTask::Kind::kClear) {
    out.achieves_task = S == 0;
  } else {
    const int t = model.indexOf(plan.task.target);
    out.achieves_task = t >= 0 && !(S & objectBit(t));
  }
  return out;
}

}  // namespace cairn::reasoning
