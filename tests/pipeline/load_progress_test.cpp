// pipeline::loadProbabilisticScene / loadSupportGraph on a .pcd: the fitting progress callback
// (PipelineOptions::fit_progress) and the object limit (PipelineOptions::max_objects).

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "cairn/core/error.h"
#include "cairn/pipeline/pipeline.h"

namespace cairn::pipeline {
namespace {

const std::string kScene = std::string(CAIRN_SOURCE_DIR) + "/examples/scene.pcd";

TEST(PipelineLoad, FitProgressCountsEveryObjectOfTheCloud) {
  PipelineOptions options;
  options.fit.seed = 1;
  std::vector<int> done, ids;
  int total = -1;
  options.fit_progress = [&](const perception::ObjectFitSummary& s, int d, int t) {
    done.push_back(d);
    ids.push_back(s.id);
    total = t;
  };
  const perception::ProbabilisticScene scene = loadProbabilisticScene(kScene, options);
  ASSERT_EQ(total, static_cast<int>(scene.objects.size()));
  ASSERT_EQ(done.size(), scene.objects.size());
  for (size_t i = 0; i < done.size(); ++i) EXPECT_EQ(done[i], static_cast<int>(i) + 1);
  std::sort(ids.begin(), ids.end());
  std::vector<int> scene_ids;
  for (const perception::ObjectDistribution& o : scene.objects) scene_ids.push_back(o.id);
  std::sort(scene_ids.begin(), scene_ids.end());
  EXPECT_EQ(ids, scene_ids);
  // The callback does not change the fit.
  PipelineOptions quiet = options;
  quiet.fit_progress = nullptr;
  EXPECT_EQ(toJson(loadProbabilisticScene(kScene, quiet)).dump(), toJson(scene).dump());
}

TEST(PipelineLoad, TooManyObjectsAreRefusedBeforeFitting) {
  PipelineOptions options;
  options.max_objects = 3;  // the example scene has 7
  int fitted = 0;
  options.fit_progress = [&](const perception::ObjectFitSummary&, int, int) { ++fitted; };
  for (int graph = 0; graph < 2; ++graph) {
    try {
      if (graph) {
        loadSupportGraph(kScene, options);
      } else {
        loadProbabilisticScene(kScene, options);
      }
      FAIL() << "7 objects accepted with max_objects 3";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("scene.pcd: 7 objects, more than the 3 this command"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(fitted, 0);
  options.max_objects = -1;
  EXPECT_FALSE(options.isValid(nullptr));
}

}  // namespace
}  // namespace cairn::pipeline
