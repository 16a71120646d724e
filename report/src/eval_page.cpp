// The evaluation page's data (scores recomputed from the collected hypotheses with
// support_metrics.h, reliability bins, per-scene misses and false edges) and the page around it.
#include "cairn/report/eval_page.h"

#include <algorithm>
#include <array>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "cairn/core/error.h"
#include "cairn/core/scene.h"
#include "cairn/report/camera_image.h"
#include "eval_page_script.h"
#include "html.h"

namespace cairn::report {
namespace {

using nlohmann::json;

constexpr int kBins = 10;
constexpr int kThumbnailStep = 5;

struct SceneEntry {
  eval::SceneSupportTruth truth;
  std::optional<CameraImage> thumbnail;
  std::map<std::string, reasoning::SupportProbabilities> hypotheses;
};

// Predicted P against observed frequency, 10 equal-width bins (P = 1 in the last).
struct Reliability {
  std::array<long, kBins> count{};
  std::array<double, kBins> p{};
  std::array<long, kBins> truth{};
  void add(double prob, bool is_true) {
    const int b = std::clamp(static_cast<int>(prob * kBins), 0, kBins - 1);
    ++count[b];
    p[b] += prob;
    truth[b] += is_true;
  }
  json toJson() const {
    json bins = json::array();
    for (int b = 0; b < kBins; ++b) {
      if (count[b] == 0) continue;
      bins.push_back({{"lo", b / double(kBins)},
                      {"hi", (b + 1) / double(kBins)},
                      {"count", count[b]},
                      {"mean_p", rounded(p[b] / count[b], 4)},
                      {"frequency", rounded(double(truth[b]) / count[b], 4)}});
    }
    return bins;
  }
};

json scoreJson(const eval::SupportScore& s) {
  return {{"precision", rounded(s.precision(), 4)}, {"recall", rounded(s.recall(), 4)},
          {"f1", rounded(s.f1(), 4)},               {"brier", rounded(s.brier(), 4)},
          {"ece", rounded(s.ece(), 4)},             {"edges", s.truthEdges()},
          {"pairs", s.pairs()}};
}

std::string edgeName(int a, int b) {
  return (a == kTableId ? std::string("table") : std::to_string(a)) + "->" + std::to_string(b);
}

}  // namespace

struct EvalPage::Data {
  std::vector<std::string> methods;
  std::string title;
  std::vector<SceneEntry> scenes;
};

EvalPage::EvalPage(std::vector<std::string> methods, std::string title)
    : d_(std::make_unique<Data>()) {
  throwInputErrorUnless(!methods.empty(), "eval page: no method");
  d_->methods = std::move(methods);
  d_->title = std::move(title);
}

EvalPage::~EvalPage() = default;

void EvalPage::addScene(const eval::SceneSupportTruth& truth,
                        const perception::PointCloudScene* cloud) {
  SceneEntry e;
  e.truth = truth;
  if (cloud) {
    CameraImageOptions thumb;
    thumb.step = kThumbnailStep;
    e.thumbnail = cameraImageOf(*cloud, thumb);
  }
  d_->scenes.push_back(std::move(e));
}

void EvalPage::addResult(const std::string& method,
                         const reasoning::SupportProbabilities& hypothesis) {
  if (d_->scenes.empty()) throw std::logic_error("EvalPage::addResult before addScene");
  if (std::find(d_->methods.begin(), d_->methods.end(), method) == d_->methods.end()) {
    throw std::logic_error("EvalPage::addResult: unknown method " + method);
  }
  d_->scenes.back().hypotheses[method] = hypothesis;
}

int EvalPage::scenes() const { return static_cast<int>(d_->scenes.size()); }

std::string EvalPage::html() const {
  // The scenes are ranked, and their misses listed, by cairn's own method when it was evaluated.
  const bool has_prob =
      std::find(d_->methods.begin(), d_->methods.end(), "prob") != d_->methods.end();
  const std::string primary = has_prob ? std::string("prob") : d_->methods.front();
  std::map<std::string, eval::SceneScore> totals;
  std::map<std::string, std::map<std::string, eval::SceneScore>> categories;
  std::map<std::string, Reliability> reliability;
  json scenes = json::array();
  for (const SceneEntry& e : d_->scenes) {
    const eval::SceneSupportTruth& t = e.truth;
    const std::set<std::pair<int, int>> truth(t.support.begin(), t.support.end());
    json sj = {{"name", t.name}, {"category", t.category}, {"objects", t.objects},
               {"scores", json::object()}};
    for (const std::string& m : d_->methods) {
      const auto it = e.hypotheses.find(m);
      const reasoning::SupportProbabilities none;
      const reasoning::SupportProbabilities& p = it == e.hypotheses.end() ? none : it->second;
      const eval::SceneScore s = eval::scoreScene(t, p);
      for (eval::SceneScore* sum : {&totals[m], &categories[m][t.category]}) {
        sum->all.merge(s.all);
        sum->no_table.merge(s.no_table);
      }
      sj["scores"][m] = {{"f1", rounded(s.all.f1(), 4)}, {"brier", rounded(s.all.brier(), 4)}};
      // The candidate pairs of support_metrics.h: A in objects and the table, B in objects.
      json missed = json::array(), false_edges = json::array();
      for (int b : t.objects) {
        std::vector<int> supporters = t.objects;
        supporters.push_back(kTableId);
        for (int a : supporters) {
          if (a == b) continue;
          const auto found = p.find({a, b});
          const double prob = found == p.end() ? 0.0 : found->second;
          const bool is_true = truth.count({a, b}) > 0;
          reliability[m].add(prob, is_true);
          if (m != primary) continue;
          if (is_true && prob <= 0.5) missed.push_back({edgeName(a, b), rounded(prob, 3)});
          if (!is_true && prob > 0.5) false_edges.push_back({edgeName(a, b), rounded(prob, 3)});
        }
      }
      if (m == primary) {
        sj["missed"] = missed;
        sj["false"] = false_edges;
      }
    }
    if (e.thumbnail) {
      const CameraImage& c = *e.thumbnail;
      sj["camera"] = {{"fx", c.intrinsics.fx},         {"fy", c.intrinsics.fy},
                      {"cx", c.intrinsics.cx},         {"cy", c.intrinsics.cy},
                      {"width", c.intrinsics.width},   {"height", c.intrinsics.height},
                      {"objects", c.objects},          {"points", c.points},
                      {"object", base64(c.object.data(), c.object.size())},
                      {"grey", base64(c.grey.data(), c.grey.size())}};
    }
    scenes.push_back(sj);
  }
  // Worst first: lowest F1 of the first method, then highest Brier, then by name.
  std::stable_sort(scenes.begin(), scenes.end(), [&](const json& a, const json& b) {
    const double fa = a["scores"][primary]["f1"], fb = b["scores"][primary]["f1"];
    if (fa != fb) return fa < fb;
    const double ba = a["scores"][primary]["brier"], bb = b["scores"][primary]["brier"];
    if (ba != bb) return ba > bb;
    return a["name"].get<std::string>() < b["name"].get<std::string>();
  });
  json methods = json::array();
  for (const std::string& m : d_->methods) {
    json cats = json::object();
    for (const auto& [c, s] : categories[m]) cats[c] = scoreJson(s.all);
    methods.push_back({{"name", m},
                       {"all", scoreJson(totals[m].all)},
                       {"no_table", scoreJson(totals[m].no_table)},
                       {"categories", cats},
                       {"reliability", reliability[m].toJson()}});
  }
  const json data = {{"title", d_->title}, {"primary", primary}, {"methods", methods},
                     {"scenes", scenes}};
  std::string page = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>";
  page += escapeHtml(d_->title);
  page += "</title>\n<style>\n";
  page += kEvalPageStyle;
  page += "</style>\n</head>\n<body>\n";
  page += kEvalPageBody;
  page += "<script>\nconst CAIRN_EVAL = ";
  page += scriptJson(data);
  page += ";\n";
  page += kEvalPageScript;
  page += "</script>\n</body>\n</html>\n";
  return page;
}

}  // namespace cairn::report
