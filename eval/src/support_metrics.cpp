#include "cairn/eval/support_metrics.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "cairn/core/scene.h"

namespace cairn::eval {

void SupportScore::addPair(double p, bool truth) {
  ++pairs_;
  const bool hyp = p > 0.5;
  truth_ += truth ? 1 : 0;
  hyp_ += hyp ? 1 : 0;
  tp_ += (truth && hyp) ? 1 : 0;
  const double t = truth ? 1.0 : 0.0;
  squared_error_ += (p - t) * (p - t);
  const int bin = std::clamp(static_cast<int>(p * kBins), 0, kBins - 1);
  ++bin_count_[bin];
  bin_p_[bin] += p;
  bin_truth_[bin] += t;
}

void SupportScore::merge(const SupportScore& o) {
  pairs_ += o.pairs_;
  truth_ += o.truth_;
  hyp_ += o.hyp_;
  tp_ += o.tp_;
  squared_error_ += o.squared_error_;
  for (int i = 0; i < kBins; ++i) {
    bin_count_[i] += o.bin_count_[i];
    bin_p_[i] += o.bin_p_[i];
    bin_truth_[i] += o.bin_truth_[i];
  }
}

double SupportScore::precision() const {
  return hyp_ > 0 ? static_cast<double>(tp_) / static_cast<double>(hyp_) : 0.0;
}
double SupportScore::recall() const {
  return truth_ > 0 ? static_cast<double>(tp_) / static_cast<double>(truth_) : 0.0;
}
double SupportScore::f1() const {
  const double p = precision(), r = recall();
  return p + r > 0.0 ? 2.0 * p * r / (p + r) : 0.0;
}
double SupportScore::brier() const {
  return pairs_ > 0 ? squared_error_ / static_cast<double>(pairs_) : 0.0;
}
double SupportScore::ece() const {
  if (pairs_ == 0) return 0.0;
  double e = 0.0;
  for (int i = 0; i < kBins; ++i) {
    if (bin_count_[i] == 0) continue;
    const double n = static_cast<double>(bin_count_[i]);
    e += n / static_cast<double>(pairs_) * std::abs(bin_p_[i] / n - bin_truth_[i] / n);
  }
  return e;
}

nlohmann::json SupportScore::toJson() const {
  return {{"precision", precision()}, {"recall", recall()},  {"f1", f1()},
          {"brier", brier()},         {"ece", ece()},        {"pairs", pairs_},
          {"edges", truth_},          {"hypothesis_edges", hyp_}, {"tp", tp_}};
}

SceneScore scoreScene(const SceneSupportTruth& truth,
                      const reasoning::SupportProbabilities& hypothesis) {
  SceneScore score;
  const std::set<std::pair<int, int>> edges(truth.support.begin(), truth.support.end());
  const std::set<int> objects(truth.objects.begin(), truth.objects.end());
  std::vector<int> supporters(truth.objects.begin(), truth.objects.end());
  supporters.push_back(kTableId);
  for (int a : supporters) {
    for (int b : truth.objects) {
      if (a == b) continue;
      auto it = hypothesis.find({a, b});
      const double p = it == hypothesis.end() ? 0.0 : std::clamp(it->second, 0.0, 1.0);
      const bool t = edges.count({a, b}) > 0;
      score.all.addPair(p, t);
      if (a != kTableId) score.no_table.addPair(p, t);
    }
  }
  for (const auto& [pair, p] : hypothesis) {
    const bool a_known = pair.first == kTableId || objects.count(pair.first) > 0;
    if (p > 0.0 && (!a_known || objects.count(pair.second) == 0)) ++score.unknown_ids;
  }
  return score;
}

}  // namespace cairn::eval
