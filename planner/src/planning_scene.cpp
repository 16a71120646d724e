#include "cairn/planner/planning_scene.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "cairn/core/error.h"

namespace cairn::planner {

int PlanningScene::indexOf(int id) const {
  for (size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> PlanningScene::objectIds() const {
  std::vector<int> ids;
  ids.reserve(objects.size());
  for (const PlanningObject& o : objects) ids.push_back(o.id);
  return ids;
}

Scene PlanningScene::meanScene() const {
  Scene s;
  s.table = table;
  s.gravity = gravity;
  for (const PlanningObject& o : objects) s.objects.push_back({o.id, o.primitive});
  return s;
}

std::string PlanningScene::problem() const {
  const std::string name = source.empty() ? "planning scene" : source;
  const std::string t = table.problem();
  if (!t.empty()) return name + ": " + t;
  if (!gravity.allFinite() || gravity.norm() < 1e-9) {
    return name + ": gravity must be finite and non-zero";
  }
  for (size_t i = 0; i < objects.size(); ++i) {
    const PlanningObject& o = objects[i];
    const std::string obj = name + ": object " + std::to_string(o.id);
    if (o.id < 2) return obj + ": ids start at 2 (1 is the table)";
    if (i > 0 && objects[i - 1].id >= o.id) return name + ": object ids must be distinct, sorted";
    const std::string p = o.primitive.problem();
    if (!p.empty()) return obj + ": " + p;
    if (!std::isfinite(o.inflation) || o.inflation < 0.0) {
      return obj + ": inflation must be finite and >= 0";
    }
  }
  return {};
}

bool UncertaintyInflation::isValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!std::isfinite(sigma_multiplier) || sigma_multiplier < 0.0) {
    return fail("sigma_multiplier must be finite and >= 0");
  }
  if (!std::isfinite(margin) || margin < 0.0) return fail("margin must be finite and >= 0");
  if (!std::isfinite(max_inflation) || max_inflation < margin) {
    return fail("max_inflation must be finite and >= margin");
  }
  return true;
}

double positionInflation(const perception::PrimitiveDistribution& distribution,
                         const UncertaintyInflation& options) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("uncertainty inflation: " + why);
  throwInputErrorUnless(!distribution.empty(), "uncertainty inflation: empty distribution");
  const auto& g = distribution.gaussian(distribution.mostLikelyType());
  double sigma = 0.0;
  if (g && g->covariance.rows() >= 3 && g->covariance.cols() >= 3) {
    const Eigen::Matrix3d P = g->covariance.topLeftCorner<3, 3>();
    if (P.allFinite()) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (P + P.transpose()),
                                                         Eigen::EigenvaluesOnly);
      sigma = std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()));
    }
  }
  return std::min(options.max_inflation, options.sigma_multiplier * sigma + options.margin);
}

PlanningScene planningSceneFrom(const perception::ProbabilisticScene& scene,
                                const UncertaintyInflation& options) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("uncertainty inflation: " + why);
  PlanningScene out;
  out.source = scene.source;
  out.table = scene.table;
  out.gravity = scene.gravity;
  for (const perception::ObjectDistribution& o : scene.objects) {
    if (!o.fit || o.distribution.empty()) {
      out.unmodelled.push_back(o.id);
      continue;
    }
    out.objects.push_back(
        {o.id, o.distribution.mostLikely(), positionInflation(o.distribution, options)});
  }
  std::sort(out.objects.begin(), out.objects.end(),
            [](const PlanningObject& a, const PlanningObject& b) { return a.id < b.id; });
  const std::string problem = out.problem();
  throwInputErrorUnless(problem.empty(), problem);
  return out;
}

PlanningScene planningSceneFrom(const Scene& scene, double inflation, const std::string& source) {
  throwInputErrorUnless(std::isfinite(inflation) && inflation >= 0.0,
                        "planning scene: inflation must be finite and >= 0");
  PlanningScene out;
  out.source = source;
  out.table = scene.table;
  out.gravity = scene.gravity;
  for (const SceneObject& o : scene.objects) out.objects.push_back({o.id, o.primitive, inflation});
  std::sort(out.objects.begin(), out.objects.end(),
            [](const PlanningObject& a, const PlanningObject& b) { return a.id < b.id; });
  const std::string problem = out.problem();
  throwInputErrorUnless(problem.empty(), problem);
  return out;
}

}  // namespace cairn::planner
