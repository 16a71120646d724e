// The modified RANSAC's cost: fit time per object against point count and iterations k, and
// hypotheses scored per second side by side with PCL's RANSAC with normals on the same clouds
// and iteration counts.
//
// What is counted:
// - PCL: the pipeline of SACSegmentationFromNormals::segment built directly (model,
//   RandomSampleConsensus, no coefficient optimization) so that its work can be counted:
//   "pcl scored/run" is the number of hypotheses PCL really scored (countWithinDistance calls;
//   with probability 1 the adaptive stop is off and RANSAC scores k + 1 = 301 hypotheses);
//   "pcl rejected/run" the samples computeModelCoefficients rejected (not iterations for PCL,
//   but their time is included). PCL's rate = scored / its time. Its normal estimation is
//   excluded. Models: SACMODEL_CYLINDER (normals, weight 0.1), SACMODEL_SPHERE (what
//   SACSegmentationFromNormals runs for SACMODEL_SPHERE: it ignores the normals, and PCL's
//   distance loop for it is the cheap one, ~3 us per hypothesis at 1000 points) and
//   SACMODEL_NORMAL_SPHERE (the sphere with normals, weight 0.1, ~70 us).
// - cairn: fitObject with every point scored (scoring_points = 0, as PCL does); each iteration
//   fits and scores a box, a cylinder (the best of up to two readings of the sample) and a
//   sphere; its per-type rate is (iterations that produced a fit) / (fit time). The fit time
//   includes everything fitObject does (normals, sampling, completion on the fixed subsample of
//   completion_points = 500 points, scoring on all points, table contact, hidden extents, the
//   Gaussians).
// - Time: CPU time of the process for both (the machine is shared; both are single-threaded).
// BM_RateRatio reports cairn's per-type rate over PCL's (> 1: cairn is faster per type while
// fitting three types).
#include <benchmark/benchmark.h>
#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_cylinder.h>
#include <pcl/sample_consensus/sac_model_normal_sphere.h>
#include <pcl/sample_consensus/sac_model_sphere.h>
#include <pcl/search/kdtree.h>

#include <chrono>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <type_traits>

#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_builder.h"

namespace {

// CPU time of the process, s: the machine is shared, and wall time would charge either side with
// the others' load. (fitObject and PCL's RANSAC are single-threaded.)
double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
constexpr double kThreshold = 0.008;  // inlier threshold for both, m

enum class Shape { kCylinder, kSphere };

// A rendered object (about 20000 points up close) and its scene.
struct Rendered {
  cairn::perception::PointCloudScene scene;
  cairn::perception::DepthImage depth;
};

const Rendered& rendered(Shape shape) {
  static const Rendered* cache[2] = {nullptr, nullptr};
  const int i = static_cast<int>(shape);
  if (!cache[i]) {
    namespace syn = cairn::synthetic;
    syn::SceneBuilder b;
    if (shape == Shape::kCylinder) {
      b.addUprightCylinderOnTable(0.06, 0.25, 0.0, 0.0);
    } else {
      b.addSphereOnTable(0.12, 0.0, 0.0);
    }
    const Eigen::Isometry3d X_WC =
        syn::lookAt(Eigen::Vector3d(0.0, -0.45, 0.5), Eigen::Vector3d(0.0, 0.0, 0.1));
    cairn::Rng rng(3);
    cairn::PointCloud cloud =
        syn::renderScene(b.scene(), X_WC, syn::CameraIntrinsics{}, syn::RenderOptions{}, rng);
    auto* r = new Rendered;
    r->scene = cairn::perception::makeScene(std::move(cloud), "bench",
                                            cairn::perception::SceneLoadOptions{});
    r->depth = cairn::perception::DepthImage::fromCloud(r->scene.cloud);
    cache[i] = r;
  }
  return *cache[i];
}

// The object's points, randomly subsampled to n (all if fewer).
cairn::perception::ObjectPoints objectPoints(Shape shape, int n) {
  cairn::perception::ObjectPoints o = rendered(shape).scene.objects.front();
  cairn::Rng rng(11);
  std::shuffle(o.points.begin(), o.points.end(), rng);
  if (static_cast<int>(o.points.size()) > n) o.points.resize(static_cast<std::size_t>(n));
  o.pixel.clear();
  return o;
}

struct PclInput {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  pcl::PointCloud<pcl::Normal>::Ptr normals{new pcl::PointCloud<pcl::Normal>};
};

PclInput pclInput(const cairn::perception::ObjectPoints& o) {
  PclInput in;
  for (const Eigen::Vector3f& p : o.points) in.cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  ne.setSearchMethod(tree);
  ne.setInputCloud(in.cloud);
  ne.setRadiusSearch(0.015);
  ne.compute(*in.normals);
  return in;
}

// PCL's model with counters: fits attempted, fits rejected by computeModelCoefficients (PCL
// does not count them as iterations, but they cost time) and hypotheses scored
// (countWithinDistance calls). The overrides only delegate.
template <typename Base>
class Counted : public Base {
 public:
  using Base::Base;
  bool computeModelCoefficients(const pcl::Indices& samples,
                                Eigen::VectorXf& coefficients) const override {
    ++fits;
    const bool ok = Base::computeModelCoefficients(samples, coefficients);
    if (!ok) ++rejected;
    return ok;
  }
  std::size_t countWithinDistance(const Eigen::VectorXf& coefficients,
                                  const double threshold) const override {
    ++scored;
    return Base::countWithinDistance(coefficients, threshold);
  }
  mutable long fits = 0, rejected = 0, scored = 0;
};

struct PclCounts {
  long fits = 0, rejected = 0, scored = 0;
};

// What SACSegmentationFromNormals::segment does for these model types, built directly so that the
// scored hypotheses can be counted: the model (cylinder: normal distance weight 0.1; radius
// limits as cairn's), RandomSampleConsensus with max k iterations and probability 1 (log(1 - p)
// = -inf: the adaptive stop never triggers; PCL then scores k + 1 hypotheses), no coefficient
// optimization, the final inlier selection.
template <typename Model>
PclCounts pclRun(const PclInput& in, int k, bool with_normals) {
  auto model = std::make_shared<Counted<Model>>(in.cloud, false);
  if constexpr (std::is_base_of_v<pcl::SampleConsensusModelFromNormals<pcl::PointXYZ, pcl::Normal>,
                                  Model>) {
    if (with_normals) {
      model->setInputNormals(in.normals);
      model->setNormalDistanceWeight(0.1);
    }
  }
  model->setRadiusLimits(0.005, 0.5);
  pcl::RandomSampleConsensus<pcl::PointXYZ> sac(model, kThreshold);
  sac.setMaxIterations(k);
  sac.setProbability(1.0);
  sac.computeModel();
  pcl::Indices inliers;
  sac.getInliers(inliers);
  benchmark::DoNotOptimize(inliers.data());
  return {model->fits, model->rejected, model->scored};
}

// PCL's models: SACMODEL_CYLINDER (with normals), SACMODEL_SPHERE (what
// SACSegmentationFromNormals uses for SACMODEL_SPHERE: it does not read the normals; its distance
// loop is PCL's vectorized one) and SACMODEL_NORMAL_SPHERE (the sphere with normals, weight 0.1).
enum class PclModel { kCylinder, kSphere, kNormalSphere };

PclCounts pclSegment(const PclInput& in, PclModel model, int k) {
  using P = pcl::PointXYZ;
  using N = pcl::Normal;
  switch (model) {
    case PclModel::kCylinder:
      return pclRun<pcl::SampleConsensusModelCylinder<P, N>>(in, k, true);
    case PclModel::kSphere:
      return pclRun<pcl::SampleConsensusModelSphere<P>>(in, k, false);
    case PclModel::kNormalSphere:
      return pclRun<pcl::SampleConsensusModelNormalSphere<P, N>>(in, k, true);
  }
  return {};
}

cairn::perception::FitterOptions fitterOptions(int k, bool score_all) {
  cairn::perception::FitterOptions o;
  o.iterations = k;
  o.inlier_threshold = kThreshold;
  if (score_all) o.scoring_points = 0;
  return o;
}

void cairnFit(const cairn::perception::ObjectPoints& o, Shape shape,
              const cairn::perception::FitterOptions& options) {
  const Rendered& r = rendered(shape);
  cairn::Rng rng(5);
  const cairn::perception::ObjectDistribution d =
      cairn::perception::fitObject(o, r.scene.table, r.scene.gravity, options, rng, &r.depth);
  benchmark::DoNotOptimize(d.point_count);
}

/// cairn's fit of one object: range(0) points, range(1) iterations, range(2) = 1 scores every
/// point (0: the default subsample of 500).
void BM_CairnFit(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), k = static_cast<int>(state.range(1));
  const cairn::perception::ObjectPoints o = objectPoints(Shape::kCylinder, n);
  const cairn::perception::FitterOptions options = fitterOptions(k, state.range(2) != 0);
  for (auto _ : state) cairnFit(o, Shape::kCylinder, options);
  state.counters["points"] = static_cast<double>(o.points.size());
  state.counters["hyp/s per type"] =
      benchmark::Counter(static_cast<double>(k) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CairnFit)
    ->ArgsProduct({{1000, 4000, 16000}, {100, 300, 1000}, {0}})
    ->ArgsProduct({{1000, 4000, 16000}, {300}, {1}})
    ->Unit(benchmark::kMillisecond);

// range(2) of the PCL benchmarks: 0 cylinder cloud / SACMODEL_CYLINDER, 1 sphere cloud /
// SACMODEL_SPHERE, 2 sphere cloud / SACMODEL_NORMAL_SPHERE.
PclModel pclModel(std::int64_t arg) {
  return arg == 0 ? PclModel::kCylinder : (arg == 1 ? PclModel::kSphere : PclModel::kNormalSphere);
}
Shape cloudOf(std::int64_t arg) { return arg == 0 ? Shape::kCylinder : Shape::kSphere; }

void setPclCounters(benchmark::State& state, const PclCounts& c, double runs) {
  state.counters["pcl scored/run"] = static_cast<double>(c.scored) / runs;
  state.counters["pcl rejected/run"] = static_cast<double>(c.rejected) / runs;
}

/// PCL's RANSAC: range(0) points, range(1) iterations, range(2) the model (see pclModel). hyp/s
/// counts the hypotheses PCL really scored (countWithinDistance calls; the time of the rejected
/// samples is included).
void BM_PclRansac(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), k = static_cast<int>(state.range(1));
  const PclInput in = pclInput(objectPoints(cloudOf(state.range(2)), n));
  PclCounts total;
  for (auto _ : state) {
    const PclCounts c = pclSegment(in, pclModel(state.range(2)), k);
    total.fits += c.fits, total.rejected += c.rejected, total.scored += c.scored;
  }
  state.counters["points"] = static_cast<double>(in.cloud->size());
  state.counters["hyp/s"] =
      benchmark::Counter(static_cast<double>(total.scored), benchmark::Counter::kIsRate);
  setPclCounters(state, total, static_cast<double>(state.iterations()));
}
BENCHMARK(BM_PclRansac)
    ->ArgsProduct({{1000, 4000, 16000}, {300}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

/// Both on the same cloud and k: range(0) points, range(1) iterations, range(2) the PCL model
/// (see pclModel; cairn fits the cylinder or sphere cloud). cairn scores every point here, as
/// PCL does. Counters: cairn's hypotheses per type per second (k / fit time: cairn's iterations
/// that produced a fit are counted, see "cairn iterations/run"), PCL's (hypotheses it really
/// scored / its time), and their ratio.
void BM_RateRatio(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), k = static_cast<int>(state.range(1));
  const Shape shape = cloudOf(state.range(2));
  const cairn::perception::ObjectPoints o = objectPoints(shape, n);
  const PclInput in = pclInput(o);
  const cairn::perception::FitterOptions options = fitterOptions(k, true);
  const Rendered& r = rendered(shape);
  double t_cairn = 0.0, t_pcl = 0.0;
  long cairn_iterations = 0;
  PclCounts total;
  for (auto _ : state) {
    const double a = cpuSeconds();
    cairn::Rng rng(5);
    cairn::perception::ObjectFitSummary summary;
    const cairn::perception::ObjectDistribution d = cairn::perception::fitObject(
        o, r.scene.table, r.scene.gravity, options, rng, &r.depth, &summary);
    benchmark::DoNotOptimize(d.point_count);
    const double b = cpuSeconds();
    const PclCounts c = pclSegment(in, pclModel(state.range(2)), k);
    const double e = cpuSeconds();
    t_cairn += b - a;
    t_pcl += e - b;
    cairn_iterations += summary.iterations;
    total.fits += c.fits, total.rejected += c.rejected, total.scored += c.scored;
  }
  const double runs = static_cast<double>(state.iterations());
  state.counters["points"] = static_cast<double>(o.points.size());
  state.counters["cairn iterations/run"] = static_cast<double>(cairn_iterations) / runs;
  state.counters["cairn ms"] = 1e3 * t_cairn / runs;
  state.counters["pcl ms"] = 1e3 * t_pcl / runs;
  state.counters["cairn hyp/s per type"] = static_cast<double>(cairn_iterations) / t_cairn;
  state.counters["pcl hyp/s"] = static_cast<double>(total.scored) / t_pcl;
  setPclCounters(state, total, runs);
  state.counters["ratio"] = (static_cast<double>(cairn_iterations) / t_cairn) /
                            (static_cast<double>(total.scored) / t_pcl);
}
BENCHMARK(BM_RateRatio)
    ->ArgsProduct({{1000, 4000, 16000}, {300}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

/// fitScene on the 16-object mOSD scene test57 (the fit stage of support_benchmark's
/// BM_MosdEndToEnd) with the default options: range(0) worker threads. Counters: wall and CPU
/// time per fit (ms; CPU over wall shows how well the objects spread over the threads).
void BM_MosdSceneFit(benchmark::State& state) {
#ifdef CAIRN_SHARED_DIR
  const std::string path = std::string(CAIRN_SHARED_DIR) + "/datasets/mosd/test/test57.pcd";
#else
  const std::string path;
#endif
  if (path.empty() || !std::filesystem::exists(path)) {
    state.SkipWithError(("dataset not found: " + path).c_str());
    return;
  }
  const cairn::perception::PointCloudScene scene =
      cairn::perception::loadScene(path, cairn::perception::SceneLoadOptions{});
  cairn::perception::FitterOptions options;
  options.threads = static_cast<int>(state.range(0));
  double wall = 0.0, cpu = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpuSeconds();
    const cairn::perception::ProbabilisticScene p = cairn::perception::fitScene(scene, options);
    cpu += cpuSeconds() - c0;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(p.objects.data());
  }
  const double runs = static_cast<double>(state.iterations());
  state.counters["objects"] = static_cast<double>(scene.objects.size());
  state.counters["fit_ms"] = 1e3 * wall / runs;
  state.counters["fit_cpu_ms"] = 1e3 * cpu / runs;
}
BENCHMARK(BM_MosdSceneFit)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
