// The scene report's data (one JSON object embedded in the page) and the page around it. The
// drawing is done in the browser by the script of scene_report_script.cpp.
#include "cairn/report/scene_report.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "cairn/core/error.h"
#include "cairn/core/random.h"
#include "cairn/report/camera_image.h"
#include "html.h"
#include "primitive_json.h"
#include "scene_report_script.h"

namespace cairn::report {
namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v, int digits = 4) {
  return json::array({rounded(v.x(), digits), rounded(v.y(), digits), rounded(v.z(), digits)});
}

// The spread of an object's most likely type: standard deviations of centre and sizes (m) and
// the RMS orientation angle (degrees; small-angle: 2 |dq| for a box, |d axis| for a cylinder).
json spreadJson(const perception::TypeGaussian& g) {
  const Eigen::VectorXd sd = g.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  json s = {{"center", vec(sd.head<3>(), 5)}};
  constexpr double kDeg = 57.29577951308232;  // degrees per radian
  switch (g.type) {
    case PrimitiveType::kBox:
      s["size"] = vec(sd.segment<3>(7), 5);
      s["angle_deg"] = rounded(2.0 * std::sqrt(g.covariance.block<4, 4>(3, 3).trace()) * kDeg, 2);
      break;
    case PrimitiveType::kCylinder:
      s["size"] = json::array({rounded(sd(6), 5), rounded(sd(7), 5)});
      s["angle_deg"] = rounded(std::sqrt(g.covariance.block<3, 3>(3, 3).trace()) * kDeg, 2);
      break;
    case PrimitiveType::kSphere:
      s["size"] = json::array({rounded(sd(3), 5)});
      break;
  }
  return s;
}

json objectJson(const perception::ObjectDistribution& o, const SceneReportOptions& options,
                int* samples) {
  json j = {{"id", o.id}, {"points", o.point_count}, {"fit", o.fit}};
  if (!o.fit || o.distribution.empty()) {
    j["fit"] = false;
    j["problem"] = o.problem.empty() ? std::string("not fitted") : o.problem;
    return j;
  }
  const perception::PrimitiveDistribution& d = o.distribution;
  j["p"] = json::array();
  for (double p : d.probabilities()) j["p"].push_back(rounded(p, 4));
  const PrimitiveType type = d.mostLikelyType();
  j["type"] = toString(type);
  j["best"] = primitiveJson(d.mostLikely());
  j["spread"] = spreadJson(*d.gaussian(type));
  j["samples"] = json::array();
  Rng rng(splitSeed(options.seed, static_cast<std::uint64_t>(o.id)));
  for (int k = 0; k < options.outline_samples; ++k) {
    j["samples"].push_back(primitiveJson(d.sample(rng)));
    ++*samples;
  }
  return j;
}

json cameraJson(const CameraImage& image) {
  const ViewIntrinsics& in = image.intrinsics;
  return {{"fx", in.fx},           {"fy", in.fy},
          {"cx", in.cx},           {"cy", in.cy},
          {"width", in.width},     {"height", in.height},
          {"fitted", in.fitted},   {"objects", image.objects},
          {"points", image.points},
          {"object", base64(image.object.data(), image.object.size())},
          {"grey", base64(image.grey.data(), image.grey.size())}};
}

// The cloud's table and object points, thinned to at most `max_points` (every k-th), as float32
// positions and one pixel code per point (CameraImage's codes: kOther, kFirstObject + k).
json cloud3dJson(const perception::PointCloudScene& cloud, int max_points, int* drawn) {
  std::size_t total = cloud.table_points.size();
  for (const perception::ObjectPoints& o : cloud.objects) total += o.points.size();
  const std::size_t stride =
      max_points <= 0 ? 0 : std::max<std::size_t>(1, (total + max_points - 1) / max_points);
  std::vector<float> xyz;
  std::vector<std::uint8_t> code;
  std::size_t index = 0;
  auto take = [&](const Eigen::Vector3f& p, std::uint8_t c) {
    if (stride > 0 && index++ % stride == 0) {
      xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
      code.push_back(c);
    }
  };
  for (const Eigen::Vector3f& p : cloud.table_points) take(p, CameraImage::kOther);
  for (std::size_t k = 0; k < cloud.objects.size(); ++k) {
    const auto c =
        static_cast<std::uint8_t>(std::min<std::size_t>(CameraImage::kFirstObject + k, 255));
    for (const Eigen::Vector3f& p : cloud.objects[k].points) take(p, c);
  }
  *drawn = static_cast<int>(code.size());
  json objects = json::array();
  for (const perception::ObjectPoints& o : cloud.objects) objects.push_back(o.id);
  return {{"count", code.size()},
          {"objects", objects},
          {"xyz", base64Floats(xyz)},
          {"code", base64(code.data(), code.size())}};
}

void requireObject(const std::set<int>& objects, int id, const std::string& where) {
  throwInputErrorUnless(objects.count(id) > 0, [&] {
    return where + " names object " + std::to_string(id) + ", which the scene does not have";
  });
}

json stepsJson(const SceneReportInput& input, const std::set<int>& objects, int* actions) {
  json steps = json::array();
  if (!input.plan) return steps;
  const reasoning::RemovalPlan& plan = *input.plan;
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const reasoning::RemovalStep& s = plan.steps[k];
    const std::string where = "removal plan step " + std::to_string(k + 1);
    requireObject(objects, s.remove, where);
    for (int b : s.brace) requireObject(objects, b, where);
    json at_risk = json::array();
    for (std::size_t i = 0; i < s.at_risk.size(); ++i) {
      at_risk.push_back({s.at_risk[i], rounded(i < s.at_risk_probability.size()
                                                   ? s.at_risk_probability[i]
                                                   : 0.0,
                                               4)});
    }
    steps.push_back({{"remove", s.remove},
                     {"brace", s.brace},
                     {"release", s.release},
                     {"risk", rounded(s.risk, 4)},
                     {"safe", s.safe},
                     {"reason", s.reason},
                     {"at_risk", at_risk},
                     {"actions", json::array()}});
  }
  if (input.schedule) {
    for (const planner::GraspAction& a : input.schedule->actions) {
      throwInputErrorUnless(a.step >= 0 && a.step < static_cast<int>(steps.size()), [&] {
        return "grasp schedule: an action belongs to step " + std::to_string(a.step + 1) +
               " but the removal plan has " + std::to_string(steps.size()) + " steps";
      });
      requireObject(objects, a.object_id, "grasp schedule step " + std::to_string(a.step + 1));
      steps[static_cast<std::size_t>(a.step)]["actions"].push_back(
          {{"hand", planner::toString(a.hand)},
           {"action", planner::toString(a.kind)},
           {"object", a.object_id},
           {"grasp", planner::toString(a.grasp)},
           {"planned", a.planned},
           {"failure", a.planned ? "" : planner::toString(a.failure)},
           {"reason", a.reason},
           {"path_length", rounded(a.path_length, 3)},
           {"waypoints", a.path.size()}});
      ++*actions;
    }
  }
  return steps;
}

}  // namespace

bool SceneReportOptions::isValid(std::string* why) const {
  std::string problem;
  if (outline_samples < 0 || outline_samples > 100) {
    problem = "outline_samples must be in [0, 100]";
  } else if (max_points_3d < 0 || max_points_3d > 1000000) {
    problem = "max_points_3d must be in [0, 1000000]";
  } else if (three_js_path.empty()) {
    problem = "three_js_path is empty";
  }
  if (!problem.empty() && why) *why = problem;
  return problem.empty();
}

std::string buildSceneReport(const SceneReportInput& input, const SceneReportOptions& options,
                             SceneReportSummary* summary) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("report options: " + why);
  throwInputErrorUnless(!input.schedule || input.plan,
                        "report: a grasp schedule needs the removal plan it carries out");
  const std::string three = readThreeJs(options.three_js_path);
  const reasoning::SupportGraph& graph = input.graph;
  const perception::ProbabilisticScene& scene = graph.scene;
  SceneReportSummary counts;

  std::set<int> fitted;
  json objects = json::array();
  for (const perception::ObjectDistribution& o : scene.objects) {
    objects.push_back(objectJson(o, options, &counts.samples));
    if (objects.back()["fit"].get<bool>()) fitted.insert(o.id);
  }
  counts.objects = static_cast<int>(fitted.size());
  json edges = json::array();
  for (const reasoning::SupportGraphEdge& e : graph.edges) {
    edges.push_back({{"a", e.supporter}, {"b", e.supported}, {"p", rounded(e.probability, 4)},
                     {"count", e.count}});
  }
  counts.edges = static_cast<int>(graph.edges.size());

  const std::string source = scene.source.empty() ? std::string("(unnamed scene)") : scene.source;
  json header = {{"title", input.title.empty() ? source : input.title},
                 {"source", source},
                 {"method", graph.probabilistic ? std::string("prob (") + toString(graph.method) +
                                                      " per sample)"
                                                : std::string(toString(graph.method))},
                 {"m", graph.samples},
                 {"seed", graph.seed},
                 {"failed_samples", graph.failed_samples},
                 {"version", input.version}};
  if (input.plan) {
    const reasoning::RemovalPlan& p = *input.plan;
    header["plan"] = {{"task", p.task.kind == reasoning::RemovalTask::Kind::kClear
                                   ? std::string("clear the table")
                                   : "retrieve object " + std::to_string(p.task.target)},
                      {"model", p.model},
                      {"epsilon", p.epsilon},
                      {"hands", p.hands},
                      {"complete", p.complete},
                      {"total_risk", rounded(p.totalRisk(), 4)}};
  }
  if (input.schedule) {
    header["schedule"] = {{"planner", input.schedule->planner},
                          {"complete", input.schedule->complete},
                          {"steps_planned", input.schedule->steps_planned},
                          {"steps_total", input.schedule->steps_total}};
  }
  json data = {{"header", header},
               {"objects", objects},
               {"edges", edges},
               {"table", {{"normal", vec(scene.table.normal, 6)},
                          {"offset", scene.table.offset},
                          {"hull", json::array()}}},
               {"gravity", vec(scene.gravity, 4)},
               {"camera", nullptr},
               {"cloud", nullptr}};
  for (const Eigen::Vector3d& h : scene.table.hull) data["table"]["hull"].push_back(vec(h));
  if (input.cloud) {
    data["camera"] = cameraJson(cameraImageOf(*input.cloud));
    data["cloud"] = cloud3dJson(*input.cloud, options.max_points_3d, &counts.points);
  }
  data["steps"] = stepsJson(input, fitted, &counts.actions);
  counts.steps = static_cast<int>(data["steps"].size());

  std::string page;
  page.reserve(three.size() + 2'000'000);
  page += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>cairn report: ";
  page += escapeHtml(header["title"].get<std::string>());
  page += "</title>\n<style>\n";
  page += kSceneReportStyle;
  page += "</style>\n</head>\n<body>\n";
  page += kSceneReportBody;
  page += "<script>\n";
  page += three;
  page += "\n</script>\n<script>\nconst CAIRN_REPORT = ";
  page += scriptJson(data);
  page += ";\n";
  page += kSceneReportScript;
  page += "</script>\n</body>\n</html>\n";
  counts.bytes = page.size();
  if (summary) *summary = counts;
  return page;
}

}  // namespace cairn::report
