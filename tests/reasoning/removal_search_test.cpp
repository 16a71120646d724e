// The removal planner's search on hand-made per-sample support edges: exact search against brute
// force on small random models, the execution model (braces kept and released), and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <tuple>

#include "cairn/core/error.h"
#include "cairn/core/scene.h"
#include "cairn/reasoning/removal_planner.h"
#include "cairn/reasoning/support_edge_model.h"

namespace cairn::reasoning {
namespace {

using IdSet = std::set<int>;

// An independent, set-based implementation of the support-edge model and the step risk of
// removal_plan.h, used as the brute-force reference.
struct Reference {
  std::vector<int> ids;
  std::vector<SampleSupport> samples;

  IdSet unstable(std::size_t s, const IdSet& present, const IdSet& fixed) const {
    IdSet fall;
    auto movable = [&](int o) { return present.count(o) && !fixed.count(o); };
    for (int o : samples[s].not_motionless) {
      if (movable(o)) fall.insert(o);
    }
    for (const auto& [a, b] : samples[s].edges) {
      if (a != kTableId && !present.count(a) && movable(b)) fall.insert(b);
    }
    bool changed = true;
    while (changed) {
      changed = false;
      for (const auto& [a, b] : samples[s].edges) {
        if (fall.count(a) && movable(b) && !fall.count(b)) {
          fall.insert(b);
          changed = true;
        }
      }
    }
    return fall;
  }

  // Number of samples in which the step loses something.
  int risk(const IdSet& S, const IdSet& H, int r, const IdSet& B) const {
    IdSet kept;
    for (int h : H) {
      if (B.count(h) || h == r) kept.insert(h);
    }
    const bool release = kept.size() != H.size();
    IdSet after_present = S;
    after_present.erase(r);
    int count = 0;
    for (std::size_t s = 0; s < samples.size(); ++s) {
      const IdSet before = unstable(s, S, H);
      bool lost = false;
      if (release) {
        for (int o : unstable(s, S, kept)) lost |= !before.count(o) && !kept.count(o);
      }
      for (int o : unstable(s, after_present, B)) lost |= !before.count(o);
      count += lost ? 1 : 0;
    }
    return count;
  }
};

// Brute force: the best (steps, total risk) over all plans whose every step is safe.
struct BruteBest {
  bool found = false;
  int steps = std::numeric_limits<int>::max();
  long risk = std::numeric_limits<long>::max();
};

BruteBest bruteForce(const Reference& ref, const RemovalTask& task, int hands, int safe_limit) {
  BruteBest best;
  std::function<void(const IdSet&, const IdSet&, int, long)> recurse = [&](const IdSet& S,
                                                                           const IdSet& H,
                                                                           int steps, long risk) {
    const bool goal = task.kind == RemovalTask::Kind::kClear ? S.empty() : !S.count(task.target);
    if (goal) {
      if (std::tie(steps, risk) < std::tie(best.steps, best.risk)) {
        best = {true, steps, risk};
      }
      return;
    }
    if (steps >= best.steps) return;  // cannot be better
    for (int r : S) {
      std::vector<int> others;
      for (int o : S) {
        if (o != r) others.push_back(o);
      }
      // Every brace set of size <= hands - 1 (no candidate pruning).
      const int k = static_cast<int>(others.size());
      for (int mask = 0; mask < (1 << k); ++mask) {
        IdSet B;
        for (int i = 0; i < k; ++i) {
          if (mask & (1 << i)) B.insert(others[i]);
        }
        if (static_cast<int>(B.size()) > hands - 1) continue;
        const int step_risk = ref.risk(S, H, r, B);
        if (step_risk > safe_limit) continue;
        IdSet next = S;
        next.erase(r);
        recurse(next, B, steps + 1, risk + step_risk);
      }
    }
  };
  recurse(IdSet(ref.ids.begin(), ref.ids.end()), {}, 0, 0);
  return best;
}

// A random model: n objects, m samples; a random "true" support structure (each object rests on
// the table or on one or two lower objects; some lean on a neighbour or hold a neighbour
// top-down), of which each sample keeps each edge with a probability.
Reference randomReference(std::mt19937_64& rng, int n, int m) {
  Reference ref;
  for (int i = 0; i < n; ++i) ref.ids.push_back(2 + i);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::tuple<int, int, double>> edges;  // (a, b, probability)
  for (int b = 1; b < n; ++b) {
    for (int a = 0; a < b; ++a) {
      if (u(rng) < 0.35) edges.emplace_back(ref.ids[a], ref.ids[b], u(rng) < 0.5 ? 1.0 : u(rng));
    }
  }
  for (int a = 1; a < n; ++a) {
    if (u(rng) < 0.3) edges.emplace_back(ref.ids[a], ref.ids[a - 1], u(rng));  // top-down
  }
  for (int s = 0; s < m; ++s) {
    SampleSupport sample;
    for (const auto& [a, b, p] : edges) {
      if (u(rng) < p) sample.edges.emplace_back(a, b);
    }
    sample.edges.emplace_back(kTableId, ref.ids[0]);
    if (u(rng) < 0.02) sample.not_motionless.push_back(ref.ids[n - 1]);
    ref.samples.push_back(sample);
  }
  return ref;
}

TEST(RemovalSearchTest, ExactSearchMatchesBruteForceOnRandomModels) {
  std::mt19937_64 rng(20200417);
  int with_plan = 0, without_plan = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 3 + trial % 3;  // 3..5 objects
    const int m = 16;
    const Reference ref = randomReference(rng, n, m);
    const SupportEdgeModel model(ref.ids, ref.samples);
    for (int hands : {1, 2, 3}) {
      for (double epsilon : {0.0, 0.2}) {
        const int safe_limit = static_cast<int>(std::floor(epsilon * m + 1e-9));
        std::vector<RemovalTask> tasks = {RemovalTask::clear(),
                                          RemovalTask::retrieve(ref.ids[trial % n])};
        for (const RemovalTask& task : tasks) {
          SCOPED_TRACE("trial " + std::to_string(trial) + " hands " + std::to_string(hands) +
                       " epsilon " + std::to_string(epsilon) + " task " + toString(task.kind));
          RemovalPlannerOptions options;
          options.hands = hands;
          options.epsilon = epsilon;
          const RemovalPlan plan = planRemoval(model, task, options);
          const BruteBest best = bruteForce(ref, task, hands, safe_limit);
          EXPECT_EQ(plan.complete, best.found);
          EXPECT_EQ(plan.search, "exact");
          EXPECT_TRUE(plan.optimal);
          // The plan's risks follow the reference semantics step by step.
          IdSet S(ref.ids.begin(), ref.ids.end()), H;
          long total = 0;
          for (std::size_t k = 0; k < plan.steps.size(); ++k) {
            const RemovalStep& step = plan.steps[k];
            ASSERT_TRUE(S.count(step.remove));
            const IdSet B(step.brace.begin(), step.brace.end());
            ASSERT_LE(static_cast<int>(B.size()), hands - 1);
            const int r = ref.risk(S, H, step.remove, B);
            EXPECT_NEAR(step.risk, static_cast<double>(r) / m, 1e-12) << "step " << k;
            EXPECT_EQ(step.safe, r <= safe_limit);
            // Only the last step may be unsafe.
            if (k + 1 < plan.steps.size()) {
              EXPECT_TRUE(step.safe);
            }
            total += r;
            S.erase(step.remove);
            H = B;
          }
          if (best.found) {
            ++with_plan;
            EXPECT_EQ(static_cast<int>(plan.steps.size()), best.steps);
            EXPECT_EQ(total, best.risk);
          } else {
            ++without_plan;
            ASSERT_FALSE(plan.steps.empty());
            EXPECT_FALSE(plan.steps.back().safe);
            EXPECT_FALSE(plan.steps.back().reason.empty());
          }
          // verifyRemovalPlan (one view, no grouping) agrees.
          const RemovalVerification v = verifyRemovalPlan(plan, model);
          ASSERT_EQ(v.risk.size(), plan.steps.size());
          for (std::size_t k = 0; k < v.risk.size(); ++k) {
            EXPECT_DOUBLE_EQ(v.risk[k], plan.steps[k].risk);
            EXPECT_EQ(v.release[k], plan.steps[k].release);
          }
          EXPECT_EQ(v.all_safe && v.achieves_task, plan.complete);
        }
      }
    }
  }
  // The random models cover both outcomes.
  EXPECT_GT(with_plan, 100) << with_plan << " with a safe plan, " << without_plan << " without";
  EXPECT_GT(without_plan, 20) << with_plan << " with a safe plan, " << without_plan << " without";
}

// Edges of the paper's Fig. 5 in every sample: S1 (2) on the table carries the board B (3),
// whose centre of mass overhangs; the can C (4) stands on B's supported end and holds it down.
SupportEdgeModel fig5Edges(int m) {
  std::vector<SampleSupport> samples(m);
  for (auto& s : samples) s.edges = {{kTableId, 2}, {2, 3}, {4, 3}, {3, 4}};
  return SupportEdgeModel({2, 3, 4}, samples);
}

TEST(RemovalSearchTest, BraceIsKeptUntilTheBracedObjectIsRemoved) {
  const SupportEdgeModel model = fig5Edges(10);
  const RemovalPlan plan = planRemoval(model, RemovalTask::clear());
  ASSERT_TRUE(plan.complete);
  ASSERT_EQ(plan.steps.size(), 3u);
  // Either the can goes first with the board braced, or the board is slid out while the can is
  // held; in both the held object is the next one lifted, by the hand holding it (no release).
  const int first = plan.steps[0].remove, other = first == 4 ? 3 : 4;
  ASSERT_TRUE(first == 4 || first == 3) << first;
  EXPECT_EQ(plan.steps[0].brace, std::vector<int>{other});
  EXPECT_EQ(plan.steps[0].would_move, std::vector<int>{other});
  EXPECT_EQ(plan.steps[1].remove, other);
  EXPECT_TRUE(plan.steps[1].release.empty());
  EXPECT_EQ(plan.steps[2].remove, 2);
  EXPECT_DOUBLE_EQ(plan.totalRisk(), 0.0);
  EXPECT_TRUE(plan.held_at_end.empty());

  // Retrieving the can ends holding the board.
  const RemovalPlan get = planRemoval(model, RemovalTask::retrieve(4));
  ASSERT_TRUE(get.complete);
  ASSERT_EQ(get.steps.size(), 1u);
  EXPECT_EQ(get.steps[0].brace, std::vector<int>{3});
  EXPECT_EQ(get.held_at_end, std::vector<int>{3});
  EXPECT_DOUBLE_EQ(get.release_risk, 1.0);
  EXPECT_DOUBLE_EQ(plan.release_risk, 0.0);
}

TEST(RemovalSearchTest, ReleasingABraceThatStillMattersCountsAsRisk) {
  // Fig. 5 plus an independent object 5 on S1's side... 5 rests on the board's supported end
  // too: after the can goes, the board must stay braced while 5 is removed.
  std::vector<SampleSupport> samples(4);
  for (auto& s : samples) s.edges = {{kTableId, 2}, {2, 3}, {4, 3}, {3, 4}, {3, 5}, {5, 3}};
  const SupportEdgeModel model({2, 3, 4, 5}, samples);
  // The can and 5 both hold the board down; either alone suffices? No: each is a supporter in
  // every sample, so removing either one alone tips the board unless it is braced.
  RemovalPlannerOptions options;
  const RemovalPlan plan = planRemoval(model, RemovalTask::clear(), options);
  ASSERT_TRUE(plan.complete);
  ASSERT_EQ(plan.steps.size(), 4u);
  EXPECT_EQ(plan.steps[0].brace, std::vector<int>{3});
  // The second step removes the other top object still bracing the board, or the board itself
  // while bracing the remaining top object.
  EXPECT_TRUE(plan.steps[1].release.empty());
  EXPECT_DOUBLE_EQ(plan.totalRisk(), 0.0);
  // Releasing the board after the first step (plan with the board let go) is risky.
  RemovalPlan forced = plan;
  forced.steps.resize(2);
  forced.steps[1].remove = plan.steps[0].remove == 4 ? 5 : 4;
  forced.steps[1].brace = {};
  const RemovalVerification v = verifyRemovalPlan(forced, model);
  EXPECT_DOUBLE_EQ(v.risk[1], 1.0);
  EXPECT_EQ(v.release[1], std::vector<int>{3});
}

TEST(RemovalSearchTest, ObjectsRestingOnTheRemovedOneAreNotCarried) {
  // A stack 2 -> 3 -> 4 (each rests on the one below).
  std::vector<SampleSupport> samples(3);
  for (auto& s : samples) {
    s.edges = {{kTableId, 2}, {2, 3}, {3, 4}};
    s.rests_on = {{2, 3}, {3, 4}};
  }
  const SupportEdgeModel model({2, 3, 4}, samples);
  // Retrieving the bottom: without carrying, the two above go first.
  const RemovalPlan plan = planRemoval(model, RemovalTask::retrieve(2));
  ASSERT_TRUE(plan.complete);
  ASSERT_EQ(plan.steps.size(), 3u);
  EXPECT_EQ(plan.steps[0].remove, 4);
  // Allowing it: hold 3 (with 4 on it) while pulling 2 out.
  RemovalPlannerOptions carry;
  carry.allow_carrying = true;
  const RemovalPlan carried = planRemoval(model, RemovalTask::retrieve(2), carry);
  ASSERT_TRUE(carried.complete);
  ASSERT_EQ(carried.steps.size(), 1u);
  EXPECT_EQ(carried.steps[0].brace, std::vector<int>{3});
}

TEST(RemovalSearchTest, NoSafeStepGivesTheLeastRiskyUnsafeStep) {
  const SupportEdgeModel model = fig5Edges(10);
  RemovalPlannerOptions one_hand;
  one_hand.hands = 1;
  const RemovalPlan plan = planRemoval(model, RemovalTask::retrieve(4), one_hand);
  EXPECT_FALSE(plan.complete);
  ASSERT_EQ(plan.steps.size(), 1u);
  EXPECT_EQ(plan.steps[0].remove, 4);
  EXPECT_FALSE(plan.steps[0].safe);
  EXPECT_DOUBLE_EQ(plan.steps[0].risk, 1.0);
  EXPECT_EQ(plan.steps[0].at_risk, std::vector<int>{3});
  EXPECT_NE(plan.steps[0].reason.find("UNSAFE"), std::string::npos) << plan.steps[0].reason;
}

TEST(RemovalSearchTest, IndependentObjectsComeFirstWhenAGroupIsStuck) {
  std::vector<SampleSupport> samples(5);
  for (auto& s : samples) s.edges = {{2, 3}, {4, 3}, {3, 4}};  // Fig. 5 group; 5 and 6 alone
  const SupportEdgeModel model({2, 3, 4, 5, 6}, samples);
  RemovalPlannerOptions one_hand;
  one_hand.hands = 1;
  RemovalPlannerStats stats;
  const RemovalPlan plan = planRemoval(model, RemovalTask::clear(), one_hand, &stats);
  EXPECT_EQ(stats.groups, 3);
  EXPECT_EQ(stats.largest_group, 3);
  EXPECT_FALSE(plan.complete);
  ASSERT_EQ(plan.steps.size(), 3u);
  EXPECT_EQ(plan.steps[0].remove, 5);
  EXPECT_EQ(plan.steps[1].remove, 6);
  EXPECT_FALSE(plan.steps[2].safe);
}

TEST(RemovalSearchTest, BestFirstSearchOnALargeGroupStaysSafe) {
  // A tower of 20 objects: each rests on the one below (some samples also lean on the one
  // above), so the only safe order is top first.
  std::vector<int> ids;
  for (int i = 0; i < 20; ++i) ids.push_back(2 + i);
  std::mt19937_64 rng(7);
  std::vector<SampleSupport> samples(200);
  for (auto& s : samples) {
    s.edges.emplace_back(kTableId, 2);
    for (int i = 1; i < 20; ++i) s.edges.emplace_back(ids[i - 1], ids[i]);
    if (rng() % 4 == 0) s.edges.emplace_back(ids[10], ids[9]);
  }
  const SupportEdgeModel model(ids, samples);
  RemovalPlannerOptions options;
  options.exact_max_objects = 8;
  RemovalPlannerStats stats;
  const RemovalPlan plan = planRemoval(model, RemovalTask::clear(), options, &stats);
  EXPECT_EQ(plan.search, "best-first");
  ASSERT_TRUE(plan.complete);
  ASSERT_EQ(plan.steps.size(), 20u);
  int braces = 0;
  for (const auto& step : plan.steps) braces += static_cast<int>(step.brace.size());
  EXPECT_EQ(braces, 1);  // only around the top-down pair 10 -> 9
  EXPECT_EQ(plan.steps[0].remove, ids[19]);
  const RemovalVerification v = verifyRemovalPlan(plan, model);
  EXPECT_TRUE(v.all_safe);
  EXPECT_TRUE(v.achieves_task);
}

TEST(RemovalSearchTest, BadInputIsAnInputError) {
  const SupportEdgeModel model = fig5Edges(3);
  EXPECT_THROW(planRemoval(model, RemovalTask::retrieve(9)), InputError);
  EXPECT_THROW(planRemoval(model, RemovalTask::retrieve(kTableId)), InputError);
  RemovalPlannerOptions bad;
  bad.epsilon = 1.5;
  EXPECT_THROW(planRemoval(model, RemovalTask::clear(), bad), InputError);
  std::string why;
  bad = {};
  bad.hands = 0;
  EXPECT_FALSE(bad.isValid(&why));
  EXPECT_NE(why.find("hands"), std::string::npos);
  EXPECT_THROW(SupportEdgeModel({}, {SampleSupport{}}), InputError);
  EXPECT_THROW(SupportEdgeModel({2, 3}, {}), InputError);
  EXPECT_THROW(SupportEdgeModel({2, 2}, {SampleSupport{}}), InputError);
  EXPECT_THROW(SupportEdgeModel({2, 3}, {SampleSupport{{{2, 7}}, {}, {}}}), InputError);
  EXPECT_THROW(SupportEdgeModel({2, 3}, {SampleSupport{{{2, kTableId}}, {}, {}}}), InputError);
  EXPECT_THROW(SupportEdgeModel({2, 3}, {SampleSupport{{}, {8}, {}}}), InputError);
  EXPECT_THROW(SupportEdgeModel({2, 3}, {SampleSupport{{}, {}, {{2, 9}}}}), InputError);
  RemovalPlan wrong = planRemoval(model, RemovalTask::clear());
  wrong.steps[1].remove = wrong.steps[0].remove;
  EXPECT_THROW(verifyRemovalPlan(wrong, model), InputError);
}

}  // namespace
}  // namespace cairn::reasoning
