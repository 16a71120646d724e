// The modified RANSAC runs on every scene of ../shared/datasets/mosd (organized and the three
// unorganized clouds): every annotated object with enough points is fitted, P(type) sums to 1,
// the Gaussians are finite, and the document round-trips. Skipped when ../shared is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/probabilistic_scene.h"
#include "cairn/perception/scene_loader.h"

namespace cairn::perception {
namespace {

namespace fs = std::filesystem;

TEST(FitMosd, EverySceneFits) {
  const fs::path root = fs::path(CAIRN_SHARED_DIR) / "datasets" / "mosd";
  if (!fs::exists(root)) GTEST_SKIP() << "no mOSD dataset at " << root;
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.path().extension() == ".pcd") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  FitterOptions options;
  options.iterations = 40;  // every object sees every stage; accuracy is tested elsewhere
  options.seed = 1;
  int unorganized = 0;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const PointCloudScene scene = loadScene(file.string(), SceneLoadOptions{});
    unorganized += scene.cloud.isOrganized() ? 0 : 1;
    const ProbabilisticScene fit = fitScene(scene, options);
    ASSERT_EQ(fit.objects.size(), scene.objects.size());
    for (std::size_t i = 0; i < fit.objects.size(); ++i) {
      const ObjectDistribution& o = fit.objects[i];
      SCOPED_TRACE("object " + std::to_string(o.id));
      if (scene.objects[i].points.size() >= 200) {
        EXPECT_TRUE(o.fit) << o.problem;
      }
      if (!o.fit) {
        EXPECT_FALSE(o.problem.empty());
        continue;
      }
      double total = 0.0;
      for (int t = 0; t < kPrimitiveTypeCount; ++t) {
        const auto type = static_cast<PrimitiveType>(t);
        total += o.distribution.probability(type);
        if (const auto& g = o.distribution.gaussian(type)) {
          EXPECT_TRUE(g->mean.allFinite());
          EXPECT_TRUE(g->covariance.allFinite());
        }
      }
      EXPECT_NEAR(total, 1.0, 1e-9);
    }
    const std::string written = toJson(fit).dump();
    const std::string again = toJson(probabilisticSceneFromJson(toJson(fit))).dump();
    const auto diff = std::mismatch(written.begin(), written.end(), again.begin(), again.end());
    const std::size_t at = static_cast<std::size_t>(diff.first - written.begin());
    EXPECT_EQ(written, again) << "first difference at " << at << ": ..."
                              << written.substr(at > 120 ? at - 120 : 0, 160) << "... vs ..."
                              << again.substr(at > 120 ? at - 120 : 0, 160);
  }
  EXPECT_EQ(unorganized, 3) << "the dataset's README names three unorganized clouds";
}

}  // namespace
}  // namespace cairn::perception
