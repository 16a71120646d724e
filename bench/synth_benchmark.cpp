// Synthetic benchmark throughput: scenes generated per minute (placement, Bullet settling,
// support ground truth by removal, viewpoint choice), and the parts: rendering one Kinect cloud,
// the removal ground truth alone.
#include <benchmark/benchmark.h>

#include "cairn/synthetic/physics.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_generator.h"

namespace {

using cairn::Rng;
using cairn::splitSeed;
namespace syn = cairn::synthetic;

/// Whole scenes (as `cairn synth` makes them, without rendering and file output) of
/// range(0)..range(1) objects; reports scenes per second (x 60: per minute) and the mean numbers
/// of attempts and objects.
void BM_GenerateScene(benchmark::State& state) {
  syn::SceneGeneratorOptions options;
  options.min_objects = static_cast<int>(state.range(0));
  options.max_objects = static_cast<int>(state.range(1));
  std::uint64_t index = 0;
  double attempts = 0.0, objects = 0.0;
  for (auto _ : state) {
    Rng rng(splitSeed(1, index++));
    const syn::GeneratedScene g = syn::generateScene(options, rng);
    attempts += g.attempts;
    objects += static_cast<double>(g.scene_W.objects.size());
    benchmark::DoNotOptimize(g.truth.direct.data());
  }
  // Scenes per second of CPU time; times 60 for scenes per minute.
  state.counters["scenes"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["attempts"] = attempts / static_cast<double>(state.iterations());
  state.counters["objects"] = objects / static_cast<double>(state.iterations());
}
BENCHMARK(BM_GenerateScene)
    ->Args({2, 8})
    ->Args({8, 16})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(20);

/// One noisy, quantized 640x480 render of a generated scene.
void BM_RenderScene(benchmark::State& state) {
  syn::SceneGeneratorOptions options;
  options.min_objects = options.max_objects = static_cast<int>(state.range(0));
  Rng rng(7);
  const syn::GeneratedScene g = syn::generateScene(options, rng);
  Rng noise(8);
  for (auto _ : state) {
    const cairn::PointCloud cloud =
        syn::renderScene(g.scene_W, g.X_WC, syn::CameraIntrinsics{}, syn::RenderOptions{}, noise);
    benchmark::DoNotOptimize(cloud.points.data());
  }
}
BENCHMARK(BM_RenderScene)->Arg(5)->Arg(12)->Unit(benchmark::kMillisecond);

/// The removal ground truth of a settled scene (one baseline and one run per object).
void BM_SupportByRemoval(benchmark::State& state) {
  syn::SceneGeneratorOptions options;
  options.min_objects = options.max_objects = static_cast<int>(state.range(0));
  Rng rng(9);
  const syn::GeneratedScene g = syn::generateScene(options, rng);
  for (auto _ : state) {
    const syn::RemovalSupportTruth truth = syn::supportByRemoval(g.scene_W, options.physics);
    benchmark::DoNotOptimize(truth.direct.data());
  }
}
BENCHMARK(BM_SupportByRemoval)->Arg(5)->Arg(12)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
