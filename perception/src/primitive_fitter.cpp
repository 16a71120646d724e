#include "cairn/perception/primitive_fitter.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <optional>
#include <sstream>
#include <thread>

#include "cairn/core/error.h"
#include "cairn/core/parallel_for.h"
#include "cairn/core/primitive_extent.h"
#include "cairn/perception/fit_memory.h"
#include "extent_completion.h"
#include "fit_memory.h"
#include "minimal_fits.h"
#include "normal_estimation.h"
#include "primitive_scoring.h"
#include "state_alignment.h"

namespace cairn::perception {
namespace {

using detail::ExtentOptions;
using detail::FitContext;
using detail::MinimalSample;
using detail::OrientedPoint;
using detail::ScoringPoints;

// Relative weights below this are treated as zero (they cannot move mean or covariance).
constexpr double kWeightCutoff = 1e-4;
// Floor of the error scale in β: (0.5 mm)² per scoring point.
constexpr double kSseFloorPerPoint = 0.0005 * 0.0005;

using Clock = std::chrono::steady_clock;

// `count` distinct indices out of [0, n), in random order (partial Fisher-Yates).
std::vector<int> randomSubset(int n, int count, Rng& rng) {
  std::vector<int> idx(static_cast<std::size_t>(n));
  std::iota(idx.begin(), idx.end(), 0);
  count = std::min(count, n);
  for (int i = 0; i < count; ++i) {
    std::uniform_int_distribution<int> pick(i, n - 1);
    std::swap(idx[static_cast<std::size_t>(i)], idx[static_cast<std::size_t>(pick(rng))]);
  }
  idx.resize(static_cast<std::size_t>(count));
  return idx;
}

void validateInputs(const Table& table, const Eigen::Vector3d& gravity,
                    const FitterOptions& options) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("fitter options: " + why);
  why = table.problem();
  throwInputErrorUnless(why.empty(), "table: " + why);
  throwInputErrorUnless(gravity.allFinite() && gravity.norm() > 1e-9,
                        "gravity must be finite and non-zero");
}

ExtentOptions extentOptions(const FitterOptions& o) {
  ExtentOptions e;
  e.snap_distance = o.table_snap_distance;
  e.max_extension = o.max_hidden_extension;
  e.step = o.extension_step;
  e.margin = o.free_space_margin;
  e.inlier_threshold = o.inlier_threshold;
  e.min_size = o.min_size;
  return e;
}

// Everything one object's RANSAC works with.
struct ObjectRun {
  std::vector<Eigen::Vector3d> scoring;     // the scoring points
  std::vector<Eigen::Vector3d> completion;  // the first completion_points of them (random)
  std::vector<double> completion_x, completion_y, completion_z;  // the same by coordinate
  std::vector<OrientedPoint> pool;                               // sample candidates with normals
  FitContext context;
  double min_separation = 0.003;
  DepthImage local_depth;  // used when no depth image is given
  const DepthImage* depth = nullptr;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  int point_count = 0;
  std::string problem;  // non-empty: the object cannot be fitted
  // Results.
  std::array<std::vector<Hypothesis>, kPrimitiveTypeCount> hypotheses;
  std::array<int, kPrimitiveTypeCount> wins{};
  int iterations = 0;
  int redraws = 0;
  std::array<int, 4> degenerate{};  // samples per internal::Degeneracy
  // With `record`, every iteration's fits before table contact (detail::ObjectMemory).
  bool record = false;
  std::vector<Primitive> raw;
  std::vector<std::array<std::uint8_t, 3>> raw_counts;
};

void prepare(const ObjectPoints& object, const Table& table, const Eigen::Vector3d& gravity,
             const FitterOptions& options, Rng& rng, const DepthImage* depth, ObjectRun* run) {
  std::vector<Eigen::Vector3f> finite;
  finite.reserve(object.points.size());
  for (const Eigen::Vector3f& p : object.points)
    if (p.allFinite()) finite.push_back(p);
  run->point_count = static_cast<int>(finite.size());
  const int min_points = std::max(options.min_points, 3);
  if (run->point_count < min_points) {
    std::ostringstream m;
    m << "only " << run->point_count << " points, fewer than " << min_points;
    run->problem = m.str();
    return;
  }
  const int n = run->point_count;
  const int n_score = options.scoring_points > 0 ? std::min(options.scoring_points, n) : n;
  for (int i : randomSubset(n, n_score, rng)) run->scoring.push_back(finite[i].cast<double>());
  // The scoring points are in random order: their first ones are a random subsample.
  const int n_complete =
      options.completion_points > 0 ? std::min(options.completion_points, n_score) : n_score;
  run->completion.assign(run->scoring.begin(), run->scoring.begin() + n_complete);

  const std::vector<int> pool = randomSubset(n, std::min(options.sample_pool, n), rng);
  const std::vector<detail::PointNormal> normals =
      detail::estimateNormals(finite, pool, options.normal_radius, options.normal_neighbors);
  std::vector<double> curvature;
  for (const detail::PointNormal& pn : normals)
    if (pn.valid) curvature.push_back(pn.curvature);
  if (curvature.size() < 3) {
    run->problem =
        "too few points with a surface normal (neighbourhood of the normal "
        "estimation too sparse)";
    return;
  }
  // Edges and corners make poor samples: keep points up to 1.5 x the median surface variation.
  std::vector<double> sorted = curvature;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double max_curvature = std::max(1.5 * sorted[sorted.size() / 2], 0.01);
  for (std::size_t i = 0; i < pool.size(); ++i) {
    if (!normals[i].valid || normals[i].curvature > max_curvature) continue;
    run->pool.push_back(OrientedPoint{finite[pool[i]].cast<double>(), normals[i].normal});
  }
  if (run->pool.size() < 3) {
    run->problem = "too few points with a reliable surface normal";
    return;
  }

  run->up = -gravity.normalized();
  // Major horizontal direction of the points (a box seen only from its top face).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : run->scoring) mean += p;
  mean /= static_cast<double>(run->scoring.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  Eigen::Vector3d lo = run->scoring.front(), hi = run->scoring.front();
  const Eigen::Matrix3d flat = Eigen::Matrix3d::Identity() - run->up * run->up.transpose();
  for (const Eigen::Vector3d& p : run->scoring) {
    const Eigen::Vector3d d = flat * (p - mean);
    cov += d * d.transpose();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d major = eig.eigenvectors().col(2);
  major = (flat * major).normalized();
  if (!major.allFinite()) major = flat * Eigen::Vector3d::UnitX();
  if (major.norm() < 1e-6) major = flat * Eigen::Vector3d::UnitY();
  major.normalize();

  run->context.points = &run->completion;
  for (const Eigen::Vector3d& p : run->completion) {
    run->completion_x.push_back(p.x());
    run->completion_y.push_back(p.y());
    run->completion_z.push_back(p.z());
  }
  run->context.x = run->completion_x.data();
  run->context.y = run->completion_y.data();
  run->context.z = run->completion_z.data();
  run->context.up = run->up;
  run->context.major_horizontal = major;
  run->context.inlier_threshold = options.inlier_threshold;
  run->context.min_radius = options.min_radius;
  run->context.max_radius = options.max_radius;
  run->context.min_size = options.min_size;
  run->min_separation = std::clamp(0.1 * (hi - lo).norm(), 0.003, 0.02);

  if (depth && !depth->empty()) {
    run->depth = depth;
  } else {
    run->local_depth = DepthImage::fromPoints(finite, PinholeIntrinsics{});
    run->local_depth.fillWithTable(table);
    run->depth = &run->local_depth;
  }
}

// One iteration's second part: table contact of its fits against the depth image, their
// scores, the best reading per type (a hypothesis) and the iteration's winner.
template <typename Fits>
void scoreIteration(const Fits& fits, const Table& table, const FitterOptions& options,
                    const ExtentOptions& eo, const ScoringPoints& points, ObjectRun* run) {
  int winner = -1;
  double best = 0.0;
  for (int t = 0; t < kPrimitiveTypeCount; ++t) {
    std::optional<Hypothesis> chosen;
    for (const Primitive& fit : fits[t]) {
      Hypothesis h;
      h.primitive = detail::touchTable(fit, table, *run->depth, eo);
      // A solid reaching more than the inlier threshold below the table (a lying cylinder or
      // a sphere through the top face of a board, a box standing on a corner) cannot be what
      // the camera saw: the table bounds every object from below.
      if (lowestHeightAbove(h.primitive, table) < -options.inlier_threshold) continue;
      const detail::Score s = detail::scorePrimitive(h.primitive, points, options.inlier_threshold);
      h.inliers = s.inliers;
      h.sse = s.sse;
      if (!chosen || h.sse < chosen->sse) chosen = std::move(h);
    }
    if (!chosen) continue;
    if (winner < 0 || chosen->sse < best) winner = t, best = chosen->sse;
    run->hypotheses[t].push_back(std::move(*chosen));
  }
  if (winner < 0) return;  // every fit of the sample went below the table
  ++run->wins[winner];
  ++run->iterations;
}

void iterate(const Table& table, const FitterOptions& options, Rng& rng, ObjectRun* run) {
  const ScoringPoints points(run->scoring);
  const ExtentOptions eo = extentOptions(options);
  const int pool = static_cast<int>(run->pool.size());
  std::uniform_int_distribution<int> pick(0, pool - 1);
  // Per type, the candidate fits of an iteration's sample (a cylinder sample can be read in
  // several ways; the best-scoring reading is the iteration's cylinder). Reused by the
  // iterations (cleared before every fit).
  std::array<std::vector<Primitive>, kPrimitiveTypeCount> fits;
  for (int it = 0; it < options.iterations; ++it) {
    bool any = false;
    for (int attempt = 0; attempt <= options.max_redraws; ++attempt) {
      const bool last = attempt == options.max_redraws;
      int i0 = pick(rng), i1 = pick(rng), i2 = pick(rng);
      while (i1 == i0) i1 = pick(rng);
      while (i2 == i0 || i2 == i1) i2 = pick(rng);
      const MinimalSample sample = {run->pool[i0], run->pool[i1], run->pool[i2]};
      const detail::Degeneracy why = detail::sampleDegeneracy(sample, run->min_separation);
      if (why != detail::Degeneracy::kNone) {
        ++run->degenerate[static_cast<int>(why)];
        // A one-face sample is still good for a box: use it when redraws are exhausted (an
        // object seen from one face only). Other degenerate samples are never used.
        if (!last || why != detail::Degeneracy::kParallelNormals) {
          ++run->redraws;
          continue;
        }
      }
      for (auto& f : fits) f.clear();
      if (auto b = detail::fitBox(sample, run->context)) fits[0].emplace_back(*b);
      for (const Cylinder& c : detail::fitCylinders(sample, run->context)) fits[1].emplace_back(c);
      if (auto sp = detail::fitSphere(sample, run->context)) fits[2].emplace_back(*sp);
      any = !fits[0].empty() || !fits[1].empty() || !fits[2].empty();
      if (any || last) break;
      ++run->redraws;
    }
    if (!any) continue;
    if (run->record) {
      std::array<std::uint8_t, 3> counts{};
      for (int t = 0; t < kPrimitiveTypeCount; ++t) {
        counts[t] = static_cast<std::uint8_t>(fits[t].size());
        run->raw.insert(run->raw.end(), fits[t].begin(), fits[t].end());
      }
      run->raw_counts.push_back(counts);
    }
    scoreIteration(fits, table, options, eo, points, run);
  }
}

// Relative Boltzmann weights exp(-(ε - ε_min)/β) of one type's hypotheses.
std::vector<double> boltzmannWeights(const std::vector<Hypothesis>& hyps, double beta,
                                     std::size_t scoring_points) {
  double e_min = std::numeric_limits<double>::infinity();
  for (const Hypothesis& h : hyps) e_min = std::min(e_min, h.sse);
  const double b = beta * std::max(e_min, kSseFloorPerPoint * static_cast<double>(scoring_points));
  std::vector<double> w(hyps.size());
  for (std::size_t j = 0; j < hyps.size(); ++j) w[j] = std::exp(-(hyps[j].sse - e_min) / b);
  return w;
}

// The classic RANSAC answer of a run: the hypothesis with the most inliers (ties: the lower
// error), or null without hypotheses.
const Hypothesis* mostInliers(const ObjectRun& run) {
  const Hypothesis* best = nullptr;
  for (const auto& hyps : run.hypotheses)
    for (const Hypothesis& h : hyps)
      if (!best || h.inliers > best->inliers || (h.inliers == best->inliers && h.sse < best->sse))
        best = &h;
  return best;
}

ObjectRun runObject(const ObjectPoints& object, const Table& table, const Eigen::Vector3d& gravity,
                    const FitterOptions& options, Rng& rng, const DepthImage* depth,
                    bool record = false) {
  ObjectRun run;
  run.record = record;
  prepare(object, table, gravity, options, rng, depth, &run);
  if (run.problem.empty()) iterate(table, options, rng, &run);
  if (run.problem.empty() && run.iterations == 0) {
    std::ostringstream m;
    m << "no valid hypothesis in " << options.iterations << " iterations";
    int total = 0;
    for (int d : run.degenerate) total += d;
    if (total > 0) {
      m << " (degenerate samples:";
      const char* sep = " ";
      for (int d = 1; d < 4; ++d) {
        if (run.degenerate[d] == 0) continue;
        m << sep << run.degenerate[d] << " "
          << detail::toString(static_cast<detail::Degeneracy>(d));
        sep = ", ";
      }
      m << ")";
    }
    run.problem = m.str();
  }
  return run;
}

// The memory of a recorded run (its raw fits move into it).
std::shared_ptr<const detail::ObjectMemory> memoryOf(ObjectRun& run, const FitterOptions& options) {
  auto m = std::make_shared<detail::ObjectMemory>();
  m->options = options;
  m->point_count = run.point_count;
  m->problem = run.problem;
  m->scoring = run.scoring;
  m->completion = run.completion;
  m->up = run.up;
  m->redraws = run.redraws;
  m->fits = std::move(run.raw);
  m->counts = std::move(run.raw_counts);
  m->fits.shrink_to_fit();
  return m;
}

// The run of an object completed from its memory against `depth` and `table`: every kept
// iteration's fits scored again (scoreIteration), as iterate() scored them when they were made.
ObjectRun replayObject(const detail::ObjectMemory& m, const Table& table,
                       const FitterOptions& options, const DepthImage* depth) {
  struct Range {
    const Primitive* first;
    const Primitive* last;
    const Primitive* begin() const { return first; }
    const Primitive* end() const { return last; }
  };
  ObjectRun run;
  run.point_count = m.point_count;
  run.problem = m.problem;
  run.scoring = m.scoring;
  run.completion = m.completion;
  run.up = m.up;
  run.redraws = m.redraws;
  run.depth = depth;
  if (!run.problem.empty()) return run;
  const ScoringPoints points(run.scoring);
  const ExtentOptions eo = extentOptions(options);
  const Primitive* next = m.fits.data();
  for (const std::array<std::uint8_t, 3>& counts : m.counts) {
    std::array<Range, kPrimitiveTypeCount> fits;
    for (int t = 0; t < kPrimitiveTypeCount; ++t) {
      fits[t] = {next, next + counts[t]};
      next += counts[t];
    }
    scoreIteration(fits, table, options, eo, points, &run);
  }
  return run;
}

}  // namespace

bool FitterOptions::isValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto nonNegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (iterations < 1 || iterations > 10000000) return fail("iterations must be in [1, 1e7]");
  if (!positive(beta)) return fail("beta must be positive and finite");
  if (!positive(inlier_threshold)) return fail("inlier_threshold must be positive");
  if (scoring_points < 0) return fail("scoring_points must be >= 0");
  if (completion_points < 0) return fail("completion_points must be >= 0");
  if (sample_pool < 3) return fail("sample_pool must be >= 3");
  if (!positive(normal_radius)) return fail("normal_radius must be positive");
  if (normal_neighbors < 0) return fail("normal_neighbors must be >= 0");
  if (normal_neighbors > 0 && normal_neighbors < 3) return fail("normal_neighbors must be >= 3");
  if (min_points < 3) return fail("min_points must be >= 3");
  if (max_redraws < 0 || max_redraws > 1000) return fail("max_redraws must be in [0, 1000]");
  if (!positive(min_radius) || !positive(max_radius) || min_radius >= max_radius)
    return fail("need 0 < min_radius < max_radius");
  if (!positive(min_size)) return fail("min_size must be positive");
  if (!nonNegative(table_snap_distance)) return fail("table_snap_distance must be >= 0");
  if (!nonNegative(max_hidden_extension)) return fail("max_hidden_extension must be >= 0");
  if (!positive(extension_step)) return fail("extension_step must be positive");
  if (max_hidden_extension / extension_step > 10000)
    return fail("max_hidden_extension / extension_step must be at most 10000");
  if (!nonNegative(free_space_margin)) return fail("free_space_margin must be >= 0");
  if (threads < 0 || threads > 1024) return fail("threads must be in [0, 1024]");
  return true;
}

std::string FitSummary::BriefReport() const {
  std::ostringstream out;
  out << std::fixed;
  int fit = 0;
  for (const ObjectFitSummary& o : objects) {
    out << "object " << o.id << ": " << o.points << " points, ";
    if (!o.problem.empty()) {
      out << "unfit: " << o.problem << "\n";
      continue;
    }
    ++fit;
    out << o.iterations << " iterations (" << o.redraws << " redraws), wins box/cyl/sph "
        << o.wins[0] << "/" << o.wins[1] << "/" << o.wins[2] << ", averaged " << o.weighted[0]
        << "/" << o.weighted[1] << "/" << o.weighted[2] << " of " << o.hypotheses[0] << "/"
        << o.hypotheses[1] << "/" << o.hypotheses[2] << ", " << std::setprecision(3) << o.seconds
        << " s\n";
  }
  out << "total: " << objects.size() << " objects (" << fit << " fit) in " << std::setprecision(3)
      << seconds << " s on " << threads << " thread" << (threads == 1 ? "" : "s") << "\n";
  return out.str();
}

std::array<std::vector<Hypothesis>, kPrimitiveTypeCount> generateHypotheses(
    const ObjectPoints& object, const Table& table, const Eigen::Vector3d& gravity,
    const FitterOptions& options, Rng& rng, const DepthImage* depth,
    std::array<int, kPrimitiveTypeCount>* wins) {
  validateInputs(table, gravity, options);
  ObjectRun run = runObject(object, table, gravity, options, rng, depth);
  const ExtentOptions eo = extentOptions(options);
  for (auto& hyps : run.hypotheses)
    for (Hypothesis& h : hyps)
      h.hidden = detail::hiddenExtents(h.primitive, run.completion, table, *run.depth, eo);
  if (wins) *wins = run.wins;
  return run.hypotheses;
}

namespace {

// The second stage of fitting one object: hidden extents of the hypotheses that get weight
// (bounded by `obstacles`, the other objects' observed volumes), P(type), the Gaussians and the
// classic RANSAC answer. `seconds`: time already spent on the object.
ObjectDistribution finishObject(const ObjectPoints& object, ObjectRun& run, const Table& table,
                                const FitterOptions& options,
                                const std::vector<Primitive>& obstacles, double seconds,
                                ObjectFitSummary* summary) {
  const Clock::time_point start = Clock::now();
  ObjectDistribution result;
  result.id = object.id;
  result.point_count = run.point_count;
  ObjectFitSummary sum;
  sum.id = object.id;
  sum.points = run.point_count;
  sum.iterations = run.iterations;
  sum.redraws = run.redraws;
  sum.wins = run.wins;
  for (int t = 0; t < kPrimitiveTypeCount; ++t)
    sum.hypotheses[t] = static_cast<int>(run.hypotheses[t].size());

  if (run.problem.empty()) {
    const ExtentOptions eo = extentOptions(options);
    std::array<double, kPrimitiveTypeCount> p{};
    std::array<std::optional<TypeGaussian>, kPrimitiveTypeCount> gaussians, reach;
    for (int t = 0; t < kPrimitiveTypeCount; ++t) {
      const std::vector<Hypothesis>& hyps = run.hypotheses[t];
      if (hyps.empty()) continue;
      p[t] = static_cast<double>(run.wins[t]) / run.iterations;
      const std::vector<double> w = boltzmannWeights(hyps, options.beta, run.scoring.size());
      std::vector<Hypothesis> kept;
      std::vector<double> kept_w;
      for (std::size_t j = 0; j < hyps.size(); ++j) {
        if (w[j] < kWeightCutoff) continue;
        Hypothesis h = hyps[j];
        h.hidden =
            detail::hiddenExtents(h.primitive, run.completion, table, *run.depth, eo, obstacles);
        kept.push_back(std::move(h));
        kept_w.push_back(w[j]);
      }
      sum.weighted[t] = static_cast<int>(kept.size());
      const PrimitiveType type = static_cast<PrimitiveType>(t);
      gaussians[t] = detail::weightedGaussian(type, kept, kept_w, run.up);
      const bool surfaces = std::any_of(kept.begin(), kept.end(), [](const Hypothesis& h) {
        return std::any_of(h.hidden.begin(), h.hidden.end(),
                           [](const HiddenExtent& e) { return e.surface; });
      });
      if (surfaces) reach[t] = detail::weightedGaussian(type, kept, kept_w, run.up, true);
    }
    result.distribution = PrimitiveDistribution(p, gaussians, reach);
    if (const Hypothesis* best = mostInliers(run)) {
      result.best = detail::canonical(best->primitive, run.up);
    }
    result.fit = true;
  } else {
    result.fit = false;
    result.problem = run.problem;
  }
  sum.problem = result.problem;
  sum.seconds = seconds + std::chrono::duration<double>(Clock::now() - start).count();
  if (summary) *summary = sum;
  return result;
}

// The indices [0, cost.size()) by decreasing cost (ties: by index): handing out the costly work
// first keeps the workers' loads even (longest processing time first).
std::vector<std::size_t> costlyFirst(const std::vector<double>& cost) {
  std::vector<std::size_t> order(cost.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  return order;
}

// The number of hypotheses of a run that get weight (the hidden extents of the second stage are
// computed for them): its estimated cost.
double weightedCount(const ObjectRun& run, double beta) {
  if (!run.problem.empty()) return 0.0;
  double count = 0.0;
  for (const std::vector<Hypothesis>& hyps : run.hypotheses) {
    if (hyps.empty()) continue;
    for (double w : boltzmannWeights(hyps, beta, run.scoring.size()))
      if (w >= kWeightCutoff) count += 1.0;
  }
  return count;
}

}  // namespace

ObjectDistribution fitObject(const ObjectPoints& object, const Table& table,
                             const Eigen::Vector3d& gravity, const FitterOptions& options, Rng& rng,
                             const DepthImage* depth, ObjectFitSummary* summary) {
  validateInputs(table, gravity, options);
  const Clock::time_point start = Clock::now();
  ObjectRun run = runObject(object, table, gravity, options, rng, depth);
  return finishObject(object, run, table, options, {},
                      std::chrono::duration<double>(Clock::now() - start).count(), summary);
}

namespace {

// fitScene and fitSceneWithMemory: objects with an entry in `replay` are completed from it;
// with `memory`, every object's memory is kept there.
ProbabilisticScene fitSceneImpl(
    const PointCloudScene& scene, const FitterOptions& options, FitSummary* summary,
    const std::function<void(const ObjectFitSummary&)>& progress,
    const std::vector<Primitive>& other_obstacles,
    const std::map<int, std::shared_ptr<const detail::ObjectMemory>>& replay, FitMemory* memory) {
  validateInputs(scene.table, scene.gravity, options);
  const Clock::time_point start = Clock::now();
  DepthImage depth;
  if (!scene.cloud.points.empty()) {
    depth = DepthImage::fromCloud(scene.cloud);
  } else {
    std::vector<Eigen::Vector3f> all = scene.table_points;
    for (const ObjectPoints& o : scene.objects)
      all.insert(all.end(), o.points.begin(), o.points.end());
    depth = DepthImage::fromPoints(all, PinholeIntrinsics{});
  }

  ProbabilisticScene result;
  result.source = scene.source;
  result.table = scene.table;
  result.gravity = scene.gravity;
  const std::size_t n = scene.objects.size();
  result.objects.resize(n);
  std::vector<ObjectFitSummary> sums(n);
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min<int>(threads, static_cast<int>(std::max<std::size_t>(n, 1))));
  // Stage 1: the hypotheses of every object. Stage 2: hidden extents bounded by the observed
  // volumes of the other objects (each one's hypothesis with the most inliers), then the
  // distributions.
  std::vector<ObjectRun> runs(n);
  std::vector<std::shared_ptr<const detail::ObjectMemory>> memories(n);
  std::vector<double> stage1_s(n, 0.0);
  std::mutex progress_mutex;
  // The work of an object's first stage grows with its points (the normals' neighbourhoods);
  // the second stage's with its weighted hypotheses. Each stage hands out the costly objects
  // first.
  std::vector<double> cost(n);
  for (std::size_t i = 0; i < n; ++i) cost[i] = static_cast<double>(scene.objects[i].points.size());
  parallelFor(
      n, threads,
      [&](std::size_t i) {
        const Clock::time_point t0 = Clock::now();
        const auto kept = replay.find(scene.objects[i].id);
        if (kept != replay.end()) {
          runs[i] = replayObject(*kept->second, scene.table, options, &depth);
          memories[i] = kept->second;
        } else {
          Rng rng(splitSeed(options.seed, static_cast<std::uint64_t>(scene.objects[i].id)));
          runs[i] = runObject(scene.objects[i], scene.table, scene.gravity, options, rng, &depth,
                              memory != nullptr);
          if (memory) memories[i] = memoryOf(runs[i], options);
        }
        cost[i] = weightedCount(runs[i], options.beta);
        stage1_s[i] = std::chrono::duration<double>(Clock::now() - t0).count();
      },
      costlyFirst(cost));
  std::vector<std::optional<Primitive>> observed(n);
  for (std::size_t i = 0; i < n; ++i)
    if (runs[i].problem.empty())
      if (const Hypothesis* best = mostInliers(runs[i])) observed[i] = best->primitive;
  parallelFor(n, threads, [&](std::size_t i) {
    std::vector<Primitive> obstacles = other_obstacles;
    for (std::size_t j = 0; j < n; ++j)
      if (j != i && observed[j]) obstacles.push_back(*observed[j]);
    result.objects[i] = finishObject(scene.objects[i], runs[i], scene.table, options, obstacles,
                                     stage1_s[i], &sums[i]);
    runs[i] = ObjectRun();  // free the hypotheses
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress(sums[i]);
    }
  }, costlyFirst(cost));
  std::sort(result.objects.begin(), result.objects.end(),
            [](const ObjectDistribution& a, const ObjectDistribution& b) { return a.id < b.id; });
  if (memory) {
    for (std::size_t i = 0; i < n; ++i) memory->objects[scene.objects[i].id] = memories[i];
  }
  if (summary) {
    summary->objects = sums;
    std::sort(summary->objects.begin(), summary->objects.end(),
              [](const ObjectFitSummary& a, const ObjectFitSummary& b) { return a.id < b.id; });
    summary->threads = threads;
    summary->seconds = std::chrono::duration<double>(Clock::now() - start).count();
  }
  return result;
}

}  // namespace

ProbabilisticScene fitScene(const PointCloudScene& scene, const FitterOptions& options,
                            FitSummary* summary,
                            const std::function<void(const ObjectFitSummary&)>& progress,
                            const std::vector<Primitive>& other_obstacles) {
  return fitSceneImpl(scene, options, summary, progress, other_obstacles, {}, nullptr);
}

ProbabilisticScene fitSceneWithMemory(const PointCloudScene& scene, const FitterOptions& options,
                                      FitMemory* memory, const FitMemory* previous,
                                      const std::vector<int>& recomplete,
                                      const std::vector<Primitive>& other_obstacles,
                                      FitSummary* summary) {
  std::map<int, std::shared_ptr<const detail::ObjectMemory>> replay;
  for (int id : recomplete) {
    const bool present = std::any_of(scene.objects.begin(), scene.objects.end(),
                                     [&](const ObjectPoints& o) { return o.id == id; });
    throwInputErrorUnless(present, "recomplete: object " + std::to_string(id) +
                                       " is not an object of the scene");
    throwInputErrorUnless(previous && previous->holds(id, options),
                          "recomplete: object " + std::to_string(id) +
                              " has no fit memory made with these fitter options");
    replay[id] = previous->objects.at(id);
  }
  return fitSceneImpl(scene, options, summary, {}, other_obstacles, replay, memory);
}

}  // namespace cairn::perception
