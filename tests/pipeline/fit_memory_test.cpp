// The fitter's memory (cairn/perception/fit_memory.h) and re-perception completing an object
// from it (cairn/pipeline/reperception.h), on small rendered scenes.
#include "cairn/perception/fit_memory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cairn/core/error.h"
#include "cairn/core/random.h"
#include "cairn/eval/step_execution.h"
#include "cairn/pipeline/pipeline.h"
#include "cairn/pipeline/reperception.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/physics.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_builder.h"
#include "pipeline/fresh_agreement.h"

namespace cairn::pipeline {
namespace {

const Eigen::Isometry3d kCamera =
    synthetic::lookAt(Eigen::Vector3d(0.0, -0.6, 0.6), Eigen::Vector3d(0.0, 0.0, 0.05));

// A stack (bottom, top), a box 1.5 cm beside the bottom box (`near`) and one far apart.
struct World {
  Scene scene;
  int bottom = 0, top = 0, near = 0, apart = 0;
};

World world() {
  synthetic::SceneBuilder b;
  World w;
  w.bottom = b.addBoxOnTable({0.12, 0.12, 0.08}, -0.12, 0.0);
  w.top = b.addBoxOn(w.bottom, {0.08, 0.08, 0.05});
  w.near = b.addBoxOnTable({0.06, 0.08, 0.07}, -0.015, 0.0);
  w.apart = b.addBoxOnTable({0.08, 0.10, 0.12}, 0.20, 0.04);
  synthetic::SettleSummary settled;
  w.scene = synthetic::settle(b.scene(), synthetic::PhysicsOptions{}, &settled);
  EXPECT_TRUE(settled.at_rest);
  return w;
}

perception::PointCloudScene cloudOf(const Scene& scene, std::uint64_t noise,
                                    const PipelineOptions& stages) {
  Rng rng(noise);
  return sceneFromCloud(synthetic::renderScene(scene, kCamera, {}, {}, rng), "test", stages);
}

// Completing every object from the memory of the same scene gives the fit itself: the memory
// holds everything of the RANSAC that does not read the rest of the scene.
TEST(FitMemoryTest, CompletingFromTheMemoryOfTheSameSceneGivesTheSameFit) {
  const World w = world();
  PipelineOptions stages;
  const perception::PointCloudScene cloud = cloudOf(w.scene, 1, stages);
  perception::FitMemory memory;
  const perception::ProbabilisticScene fitted = fitWithMemory(cloud, stages, &memory);
  ASSERT_EQ(memory.objects.size(), cloud.objects.size());
  EXPECT_GT(memory.bytes(), 10000u * cloud.objects.size());
  EXPECT_EQ(toJson(fitted), toJson(fit(cloud, stages)));  // memory does not change the fit
  std::vector<int> all;
  for (const perception::ObjectPoints& o : cloud.objects) all.push_back(o.id);
  perception::FitMemory again;
  const perception::ProbabilisticScene completed =
      perception::fitSceneWithMemory(cloud, stages.fit, &again, &memory, all);
  EXPECT_EQ(toJson(completed), toJson(fitted));
  for (int id : all) EXPECT_EQ(again.objects.at(id), memory.objects.at(id));  // carried over
  // Bad input: an id that is not an object of the scene, an object without memory.
  perception::PointCloudScene other = cloud;
  other.objects.erase(
      std::remove_if(other.objects.begin(), other.objects.end(),
                     [&](const perception::ObjectPoints& o) { return o.id == w.top; }),
      other.objects.end());
  EXPECT_THROW(perception::fitSceneWithMemory(other, stages.fit, nullptr, &memory, {w.top}),
               InputError);  // not an object of the scene
  EXPECT_THROW(perception::fitSceneWithMemory(cloud, stages.fit, nullptr, nullptr, {w.top}),
               InputError);  // no memory
  // A memory holds for the options it was made with, the thread count aside.
  perception::FitterOptions threads = stages.fit, fewer = stages.fit;
  threads.threads = 1;
  fewer.iterations = 200;
  EXPECT_TRUE(memory.holds(w.near, threads));
  EXPECT_FALSE(memory.holds(w.near, fewer));
  EXPECT_THROW(perception::fitSceneWithMemory(cloud, fewer, nullptr, &memory, {w.near}),
               InputError);
  perception::FitMemory partial = memory;
  partial.objects.erase(w.near);
  EXPECT_THROW(perception::fitSceneWithMemory(cloud, stages.fit, nullptr, &partial, {w.near}),
               InputError);
}

// After the top of the stack is taken, the bottom box (its top face uncovered) is fitted from
// scratch, the box beside it (its points the same, a change 1.5 cm away) is completed from its
// memory, the far box keeps its fit; the graph and plan are those of a fresh perception.
TEST(FitMemoryTest, ReperceptionCompletesTheNeighbourAndGivesTheGraphOfAFreshPerception) {
  const World w = world();
  const Scene after = eval::executeStep(w.scene, {{}, w.top, {}, {}}, {}).after;
  PipelineOptions stages;
  stages.graph.samples = 200;
  const perception::PointCloudScene before_cloud = cloudOf(w.scene, 1, stages);
  const perception::PointCloudScene after_cloud = cloudOf(after, 2, stages);
  perception::FitMemory memory;
  const perception::ProbabilisticScene fitted_before = fitWithMemory(before_cloud, stages, &memory);
  ReperceptionReport report;
  perception::FitMemory next;
  const perception::ProbabilisticScene reused =
      refit(after_cloud, before_cloud, fitted_before, stages, {}, &report, &memory, &next);
  EXPECT_EQ(report.kept, std::vector<int>{w.apart});
  EXPECT_EQ(report.refitted, (std::vector<int>{w.bottom, w.near}));
  EXPECT_EQ(report.recompleted, std::vector<int>{w.near});
  EXPECT_EQ(next.objects.size(), 3u);
  EXPECT_EQ(next.objects.at(w.apart), memory.objects.at(w.apart));    // kept, carried over
  EXPECT_EQ(next.objects.at(w.near), memory.objects.at(w.near));      // completed from it
  EXPECT_NE(next.objects.at(w.bottom), memory.objects.at(w.bottom));  // fitted from scratch
  // Without the memory the neighbour is fitted from scratch: the same objects, another result.
  ReperceptionReport scratch;
  refit(after_cloud, before_cloud, fitted_before, stages, {}, &scratch);
  EXPECT_EQ(scratch.refitted, report.refitted);
  EXPECT_TRUE(scratch.recompleted.empty());

  testing::expectFreshPerceptionResults(reused, after_cloud, stages);
}

}  // namespace
}  // namespace cairn::pipeline
