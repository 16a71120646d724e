#include "cairn/checker/schedule_risk.h"

#include <algorithm>
#include <map>
#include <memory>

#include "cairn/core/error.h"

namespace cairn::checker {
namespace {

/// Sample classes in which some counted object lost its state, and per object.
class LossCounter {
 public:
  LossCounter(reasoning::StabilityView& view, int samples)
      : view_(view), weights_(view.classWeights()), samples_(samples) {}

  /// Starts an event from the state (S, H).
  void begin(reasoning::ObjectMask S, reasoning::ObjectMask H) {
    before_ = &view_.unstable(S, H);
    words_ = before_->words;
    lost_.assign(words_, 0);
    per_object_.clear();
  }

  /// Adds the objects of `counted` that are not motionless with `present` on the table and
  /// `fixed` held, but were before.
  void add(reasoning::ObjectMask present, reasoning::ObjectMask fixed,
           reasoning::ObjectMask counted) {
    const reasoning::InstabilityMap& now = view_.unstable(present, fixed);
    for (reasoning::ObjectMask mv = now.objects & counted; mv; mv &= mv - 1) {
      const int o = lowest(mv);
      const std::uint64_t* a = now.row(o);
      const std::uint64_t* b = before_->row(o);
      std::vector<std::uint64_t>& mine = per_object_[o];
      mine.resize(words_, 0);
      for (int k = 0; k < words_; ++k) {
        const std::uint64_t l = a[k] & ~(b ? b[k] : 0);
        lost_[k] |= l;
        mine[k] |= l;
      }
    }
  }

  double risk() const { return weight(lost_) / samples_; }

  std::vector<ObjectProbability> perObject(const std::vector<int>& ids) const {
    std::vector<ObjectProbability> out;
    for (const auto& [o, row] : per_object_) {
      const double p = weight(row) / samples_;
      if (p > 0.0) out.push_back({ids[o], p});
    }
    std::stable_sort(out.begin(), out.end(),
                     [](const auto& x, const auto& y) { return x.p > y.p; });
    return out;
  }

 private:
  static int lowest(reasoning::ObjectMask m) { return __builtin_ctzll(m); }

  double weight(const std::vector<std::uint64_t>& row) const {
    long w = 0;
    for (std::size_t k = 0; k < row.size(); ++k) {
      for (std::uint64_t bits = row[k]; bits; bits &= bits - 1) {
        w += weights_[k * 64 + static_cast<std::size_t>(__builtin_ctzll(bits))];
      }
    }
    return static_cast<double>(w);
  }

  reasoning::StabilityView& view_;
  const std::vector<int>& weights_;
  double samples_;
  const reasoning::InstabilityMap* before_ = nullptr;
  int words_ = 0;
  std::vector<std::uint64_t> lost_;
  std::map<int, std::vector<std::uint64_t>> per_object_;
};

}  // namespace

ScheduleRisk scheduleRisk(const reasoning::StabilityModel& model, const ScheduleSteps& steps,
                          double epsilon) {
  const int m = model.sampleCount();
  throwInputErrorUnless(m > 0, "plan check: the stability model has no samples");
  const std::vector<int>& ids = model.objectIds();
  auto bit = [&](int id, const std::string& who) {
    const int i = model.indexOf(id);
    throwInputErrorUnless(i >= 0, who + ": object " + std::to_string(id) +
                                      " is not an object of the scene");
    return reasoning::objectBit(i);
  };
  auto mask = [&](const std::vector<int>& objects, const std::string& who) {
    reasoning::ObjectMask out = 0;
    for (int id : objects) out |= bit(id, who);
    return out;
  };

  const reasoning::ObjectMask all = model.allObjects();
  std::unique_ptr<reasoning::StabilityView> view = model.view(all);
  LossCounter counter(*view, m);
  ScheduleRisk out;
  out.samples = m;
  reasoning::ObjectMask S = all;
  for (const ScheduleStep& step : steps.steps) {
    const std::string who = "schedule step " + std::to_string(step.index);
    const reasoning::ObjectMask r = bit(step.remove, who);
    const reasoning::ObjectMask H = mask(step.held_before, who) & S;
    const reasoning::ObjectMask released = mask(step.released, who);
    const reasoning::ObjectMask B = mask(step.brace, who);
    throwInputErrorUnless((S & r) != 0, who + ": removes object " + std::to_string(step.remove) +
                                            ", which is no longer on the table");
    throwInputErrorUnless((B & ~S) == 0, who + ": braces an object no longer on the table");
    const reasoning::ObjectMask kept = H & ~released;

    EventRisk e;
    counter.begin(S, H);
    if (released) counter.add(S, kept, S & ~kept);
    counter.add(S & ~r, B, S & ~r & ~B);
    e.risk = counter.risk();
    e.at_risk = counter.perObject(ids);

    counter.begin(S, H);
    counter.add(S & ~r, 0, S & ~r);
    e.risk_unbraced = counter.risk();
    e.would_move = counter.perObject(ids);

    if (e.risk > epsilon) {
      // The best single brace for this removal (with the same releases before it).
      // Objects resting on the removed one are not candidates: holding them while their
      // support is pulled out would be carrying them (the removal planner's rule).
      const reasoning::ObjectMask resting = model.restingOn()[__builtin_ctzll(r)];
      for (reasoning::ObjectMask cand = S & ~r & ~resting; cand; cand &= cand - 1) {
        const reasoning::ObjectMask b = cand & (~cand + 1);
        counter.begin(S, H);
        if (released) counter.add(S, kept, S & ~kept);
        counter.add(S & ~r, b, S & ~r & ~b);
        const double risk = counter.risk();
        if (risk < e.risk && (e.suggested_brace < 0 || risk < e.suggested_brace_risk)) {
          e.suggested_brace = ids[__builtin_ctzll(b)];
          e.suggested_brace_risk = risk;
        }
      }
    }
    out.steps.push_back(std::move(e));
    S &= ~r;
  }

  // Final releases.
  if (!steps.final_releases.empty()) {
    const std::string who = "schedule end";
    const reasoning::ObjectMask released = mask(steps.final_releases, who) & S;
    const reasoning::ObjectMask held = mask(steps.held_at_end, who) & S;
    const reasoning::ObjectMask H = held | released;
    counter.begin(S, H);
    counter.add(S, held, S & ~held);
    out.final_releases.risk = counter.risk();
    out.final_releases.at_risk = counter.perObject(ids);
  }
  return out;
}

}  // namespace cairn::checker
