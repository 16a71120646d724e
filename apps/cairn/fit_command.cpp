// cairn fit: the paper's modified RANSAC on one labelled scene: a table of P(type), the most
// likely primitive and its spread per object, and the probabilistic scene as JSON.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/pipeline/pipeline.h"
#include "command.h"
#include "common.h"
#include "option_checks.h"

namespace cairn::cli {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

struct FitArgs {
  std::string scene;
  std::string labels = "mosd";
  std::string gravity;
  std::string json;
  perception::FitterOptions fitter;
};

// "gx,gy,gz" -> vector. @throws InputError.
Eigen::Vector3d parseGravity(const std::string& text) {
  std::stringstream in(text);
  std::string item;
  std::vector<double> v;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      throwInputErrorUnless(used == item.size(), "");
    } catch (const std::exception&) {
      throw InputError("--gravity: \"" + text + "\" is not three numbers gx,gy,gz");
    }
  }
  throwInputErrorUnless(v.size() == 3, "--gravity: \"" + text + "\" is not three numbers gx,gy,gz");
  const Eigen::Vector3d g(v[0], v[1], v[2]);
  throwInputErrorUnless(g.allFinite() && g.norm() > 0.0, "--gravity must be finite and non-zero");
  return g;
}

// Largest standard deviation of a covariance block, optionally with the direction `unit`
// projected out (the quaternion / axis normalization removes it).
double largestSd(const Eigen::MatrixXd& block, const Eigen::VectorXd* unit = nullptr) {
  Eigen::MatrixXd c = block;
  if (unit) {
    const Eigen::MatrixXd P =
        Eigen::MatrixXd::Identity(c.rows(), c.cols()) - (*unit) * unit->transpose();
    c = P * c * P;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(c);
  return std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()));
}

std::string cm(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", 100.0 * metres);
  return buf;
}

// "box 12.1 x 8.0 x 20.3 cm" and the 1-sigma spread of that type's Gaussian.
void describe(const perception::ObjectDistribution& o, std::string* primitive,
              std::string* spread) {
  const PrimitiveType type = o.distribution.mostLikelyType();
  const perception::TypeGaussian& g = *o.distribution.gaussian(type);
  const Primitive p = o.distribution.mostLikely();
  std::ostringstream prim, sp;
  sp << "pos " << cm(largestSd(g.covariance.topLeftCorner(3, 3))) << " cm";
  if (const Box* b = p.box()) {
    prim << "box " << cm(b->size[0]) << " x " << cm(b->size[1]) << " x " << cm(b->size[2]) << " cm";
    const Eigen::VectorXd q = g.mean.segment<4>(3);
    char rot[32];
    std::snprintf(rot, sizeof(rot), "%.1f",
                  2.0 * kRadToDeg * largestSd(g.covariance.block(3, 3, 4, 4), &q));
    sp << ", size " << cm(std::sqrt(g.covariance(7, 7))) << "/" << cm(std::sqrt(g.covariance(8, 8)))
       << "/" << cm(std::sqrt(g.covariance(9, 9))) << " cm, rot " << rot << " deg";
  } else if (const Cylinder* c = p.cylinder()) {
    prim << "cylinder r " << cm(c->radius) << " h " << cm(c->height) << " cm";
    const Eigen::VectorXd a = g.mean.segment<3>(3);
    char rot[32];
    std::snprintf(rot, sizeof(rot), "%.1f",
                  kRadToDeg * largestSd(g.covariance.block(3, 3, 3, 3), &a));
    sp << ", r/h " << cm(std::sqrt(g.covariance(6, 6))) << "/" << cm(std::sqrt(g.covariance(7, 7)))
       << " cm, axis " << rot << " deg";
  } else {
    prim << "sphere r " << cm(p.sphere()->radius) << " cm";
    sp << ", r " << cm(std::sqrt(g.covariance(3, 3))) << " cm";
  }
  *primitive = prim.str();
  *spread = sp.str();
}

int runFit(const FitArgs& args) {
  pipeline::PipelineOptions options;
  options.load.labels = perception::labelSchemeFromString(args.labels);
  if (!args.gravity.empty()) options.load.gravity = parseGravity(args.gravity);
  options.fit = args.fitter;
  std::string why;
  if (!options.fit.isValid(&why)) throw InputError("fitter options: " + why);
  perception::SceneLoadReport report;
  const perception::PointCloudScene scene = pipeline::loadCloud(args.scene, options, &report);
  for (const std::string& w : report.warnings) std::cerr << "cairn fit: warning: " << w << "\n";

  Progress progress("fitting " + std::to_string(scene.objects.size()) + " objects",
                    static_cast<int>(scene.objects.size()));
  perception::FitSummary summary;
  const perception::ProbabilisticScene fit =
      pipeline::fit(scene, options, &summary, [&](const perception::ObjectFitSummary& s) {
        progress.step("object " + std::to_string(s.id));
      });
  progress.done();

  // With the JSON on standard output, the table goes to standard error.
  FILE* out = args.json == "-" ? stderr : stdout;
  const Table& t = fit.table;
  std::fprintf(out,
               "%s: %zu objects; table normal (%.3f, %.3f, %.3f), offset %.3f m; gravity "
               "(%.2f, %.2f, %.2f) m/s^2\n",
               args.scene.c_str(), fit.objects.size(), t.normal.x(), t.normal.y(), t.normal.z(),
               t.offset, fit.gravity.x(), fit.gravity.y(), fit.gravity.z());
  std::fprintf(out, "%6s %7s %6s %6s %6s  %-34s %s\n", "object", "points", "P(box)", "P(cyl)",
               "P(sph)", "most likely", "spread (1 sd)");
  for (const perception::ObjectDistribution& o : fit.objects) {
    if (!o.fit) {
      std::fprintf(out, "%6d %7d  unfit: %s\n", o.id, o.point_count, o.problem.c_str());
      continue;
    }
    std::string primitive, spread;
    describe(o, &primitive, &spread);
    std::fprintf(out, "%6d %7d %6.2f %6.2f %6.2f  %-34s %s\n", o.id, o.point_count,
                 o.distribution.probability(PrimitiveType::kBox),
                 o.distribution.probability(PrimitiveType::kCylinder),
                 o.distribution.probability(PrimitiveType::kSphere), primitive.c_str(),
                 spread.c_str());
  }
  std::fprintf(out, "%zu objects fitted in %.2f s on %d thread%s\n", summary.objects.size(),
               summary.seconds, summary.threads, summary.threads == 1 ? "" : "s");
  // One unfit object is reported and the others go on; a scene of which nothing can be fitted
  // is unusable input.
  const bool any_fit = std::any_of(fit.objects.begin(), fit.objects.end(),
                                   [](const perception::ObjectDistribution& o) { return o.fit; });
  throwInputErrorUnless(any_fit, args.scene + ": no object could be fitted (see the table)");

  if (!args.json.empty()) {
    nlohmann::json j = toJson(fit);
    const perception::FitterOptions& f = args.fitter;
    j["fitter"] = {{"iterations", f.iterations},
                   {"beta", f.beta},
                   {"inlier_threshold", f.inlier_threshold},
                   {"scoring_points", f.scoring_points},
                   {"completion_points", f.completion_points},
                   {"seed", f.seed},
                   {"labels", args.labels}};
    nlohmann::json objects = nlohmann::json::array();
    for (const perception::ObjectFitSummary& s : summary.objects) {
      objects.push_back({{"id", s.id},
                         {"iterations", s.iterations},
                         {"redraws", s.redraws},
                         {"wins", s.wins},
                         {"hypotheses", s.hypotheses},
                         {"weighted", s.weighted},
                         {"seconds", s.seconds}});
    }
    j["summary"] = {
        {"seconds", summary.seconds}, {"threads", summary.threads}, {"objects", objects}};
    writeJsonFile(args.json, j);
  }
  return 0;
}

}  // namespace

void addFitCommand(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<FitArgs>();
  CLI::App* cmd = app.add_subcommand(
      "fit",
      "Fit every object of a labelled scene with the modified RANSAC: P(box/cylinder/sphere) "
      "and a Gaussian per type (the probabilistic scene).");
  cmd->add_option("scene", args->scene, "labelled point cloud (.pcd)")->required();
  cmd->add_option("--labels", args->labels,
                  "label scheme: mosd, plain, or none (segment the raw cloud: RANSAC table, LCCP)")
      ->check(CLI::IsMember({"mosd", "plain", "none"}))
      ->capture_default_str();
  cmd->add_option("--iterations,-k", args->fitter.iterations, "RANSAC iterations per object")
      ->capture_default_str();
  cmd->add_option("--beta", args->fitter.beta,
                  "relative Boltzmann temperature (weight 1/e at an error larger by this fraction)")
      ->capture_default_str();
  cmd->add_option("--inlier-threshold", args->fitter.inlier_threshold,
                  "inlier distance and SSE truncation, m")
      ->capture_default_str();
  cmd->add_option("--seed", args->fitter.seed, "random seed (object o uses splitSeed(seed, o))")
      ->check(unsignedInteger())
      ->capture_default_str();
  cmd->add_option("--threads", args->fitter.threads, "worker threads (0: all cores)")
      ->capture_default_str();
  cmd->add_option("--gravity", args->gravity,
                  "gravity gx,gy,gz in the cloud's frame, m/s^2 (default: against the table's "
                  "upward normal)");
  cmd->add_option("--json", args->json, "write the probabilistic scene as JSON (- for stdout)");
  cmd->callback([&runner, args] { runner = [args] { return runFit(*args); }; });
}

}  // namespace cairn::cli
