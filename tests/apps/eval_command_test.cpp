// `cairn eval` (labelled and --segment) and `cairn eval-seg` end to end on a small dataset made by
// `cairn synth` (the project's generator): both evaluations run and score the same candidate
// pairs; the segmented one reports its segmentation; bad arguments and clouds without a table or
// without anything above it give a clear message and exit 2.
#include "apps/cli_fixture.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cairn/perception/pcd_io.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_builder.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;

using testing::readFile;

class EvalCommandTest : public testing::CliTest {
 protected:


  // A one-scene dataset DIR/NAME.pcd with DIR/support.json naming `objects` (no edges).
  void writeDataset(const std::string& dir, const PointCloud& cloud,
                    const std::vector<int>& objects) const {
    fs::create_directories(root_ / dir);
    perception::writePcd((root_ / dir / "scene.pcd").string(), cloud,
                         perception::PcdEncoding::kBinary);
    const nlohmann::json gt = {
        {"format", "support-ground-truth/1"},
        {"scenes", {{"scene", {{"category", "test"}, {"objects", objects}, {"support",
                                                                           nlohmann::json::array()}}}}}};
    std::ofstream(root_ / dir / "support.json") << gt.dump();
  }
};

// A table seen from about 1 m, with the objects `builder` holds.
PointCloud render(const synthetic::SceneBuilder& builder) {
  const Eigen::Isometry3d X_WC =
      synthetic::lookAt(Eigen::Vector3d(-0.7, 0.1, 0.75), Eigen::Vector3d(0.0, 0.0, 0.05));
  synthetic::RenderOptions options;
  options.seed = 3;
  return synthetic::renderScene(builder.scene(), X_WC, synthetic::CameraIntrinsics{}, options);
}

TEST_F(EvalCommandTest, LabelledAndSegmentedEvaluationsOfASyntheticSet) {
  ASSERT_EQ(run("synth --scenes 3 --seed 11 --objects 2..4 --out " + path("set")), 0) << err();
  const std::string common = " --dataset " + path("set") + " --gt " + path("set/support.json") +
                             " -m 20 --iterations 200 --seed 3";
  ASSERT_EQ(run("eval" + common + " --json " + path("labelled.json")), 0) << err();
  const nlohmann::json labelled = json("labelled.json");
  ASSERT_EQ(run("eval" + common + " --segment --json " + path("segmented.json")), 0) << err();
  const nlohmann::json segmented = json("segmented.json");
  EXPECT_NE(out().find("Self-segmented input (lccp"), std::string::npos) << out();
  for (const char* method : {"steq", "steq-sp", "prob"}) {
    EXPECT_NE(out().find(method), std::string::npos) << out();
  }
  EXPECT_EQ(labelled["input"], "labelled");
  EXPECT_EQ(segmented["input"], "segmented");
  EXPECT_EQ(segmented["settings"]["segmenter"], "lccp");
  const nlohmann::json& seg = segmented["segmentation"];
  EXPECT_EQ(seg["scenes"], 3);
  EXPECT_EQ(seg["failed_scenes"], 0);
  EXPECT_GE(seg["objects"].get<int>(), 6);
  EXPECT_GE(seg["segments"].get<int>(), 1);
  // The segments are scored as ground-truth objects: the same candidate pairs and true edges.
  for (const char* method : {"steq", "steq-sp", "prob"}) {
    SCOPED_TRACE(method);
    const auto& a = labelled["methods"][method]["all"];
    const auto& b = segmented["methods"][method]["all"];
    EXPECT_EQ(a["pairs"], b["pairs"]);
    EXPECT_EQ(a["edges"], b["edges"]);
    EXPECT_GT(a["pairs"].get<int>(), 0);
    EXPECT_TRUE(seg["mapping"].contains(method));
  }
  // Per scene: each segment is named with the ground-truth object it stands for, from the
  // scene's own objects.
  for (const auto& [name, scene] : segmented["scenes"].items()) {
    ASSERT_TRUE(scene.contains("segmentation")) << name;
    for (const auto& [segment, object] : scene["segmentation"]["segment_to_object"].items()) {
      EXPECT_GE(object.get<int>(), 2) << name << " segment " << segment;
    }
  }
  // Euclidean clustering as the segmenter; the same seed gives the same document.
  ASSERT_EQ(run("eval" + common + " --segment --segmenter euclidean --method prob --json " +
                path("euclidean.json")),
            0)
      << err();
  EXPECT_EQ(json("euclidean.json")["settings"]["segmenter"], "euclidean");
  ASSERT_EQ(run("eval" + common + " --segment --json " + path("segmented2.json")), 0) << err();
  EXPECT_EQ(json("segmented2.json").dump(), segmented.dump());

  // eval-seg on the same set.
  ASSERT_EQ(run("eval-seg --dataset " + path("set") + " --json " + path("seg.json")), 0) << err();
  EXPECT_EQ(json("seg.json")["overall"]["scenes"], 3);
}

TEST_F(EvalCommandTest, BadArgumentsExitTwo) {
  ASSERT_EQ(run("synth --scenes 1 --seed 5 --objects 2..2 --out " + path("set")), 0) << err();
  const std::string common =
      " --dataset " + path("set") + " --gt " + path("set/support.json") + " -m 5";
  EXPECT_EQ(run("eval" + common + " --segment --segmenter watershed"), 2);
  EXPECT_NE(err().find("--segmenter"), std::string::npos) << err();
  EXPECT_EQ(run("eval" + common + " --segmenter euclidean"), 2);  // needs --segment
  EXPECT_NE(err().find("--segment"), std::string::npos) << err();
  EXPECT_EQ(run("eval" + common + " --segment --min-fraction 0"), 2);
  EXPECT_NE(err().find("--min-fraction"), std::string::npos) << err();
  EXPECT_EQ(run("eval" + common + " --segment --method magic"), 2);
  EXPECT_NE(err().find("unknown method"), std::string::npos) << err();
  EXPECT_EQ(run("eval --segment --dataset " + path("nowhere") + " --gt " +
                path("set/support.json")),
            2);
  EXPECT_NE(err().find("not a directory"), std::string::npos) << err();
  EXPECT_EQ(run("eval --segment --dataset " + path("set") + " --gt " + path("missing.json")), 2);
  EXPECT_EQ(run("eval --help"), 0);
  EXPECT_NE(out().find("--segmenter"), std::string::npos) << out();
}

TEST_F(EvalCommandTest, NoTableOrNothingAboveItExitsTwoWithAClearMessage) {
  // An empty table: the labels are fine, the segmenter finds nothing above the table.
  writeDataset("empty", render(synthetic::SceneBuilder(1.2, 0.8)), {});
  const std::string empty = " --dataset " + path("empty") + " --gt " + path("empty/support.json");
  EXPECT_EQ(run("eval --segment -m 5" + empty), 2) << out() << err();
  EXPECT_NE(err().find("no object above the table"), std::string::npos) << err();
  EXPECT_NE(err().find("no scene could be segmented"), std::string::npos) << err();
  EXPECT_EQ(run("eval-seg --dataset " + path("empty")), 2) << out() << err();
  EXPECT_NE(err().find("no object above the table"), std::string::npos) << err();

  // No table at all: a few scattered points, labelled as an object.
  PointCloud scatter;
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  for (int i = 0; i < 300; ++i) {
    scatter.points.emplace_back(u(rng), u(rng), 1.0f + u(rng));
    scatter.labels.push_back(20);
  }
  scatter.width = 300;
  scatter.height = 1;
  writeDataset("scatter", scatter, {2});
  const std::string none =
      " --dataset " + path("scatter") + " --gt " + path("scatter/support.json");
  EXPECT_EQ(run("eval --segment -m 5" + none), 2) << out() << err();
  EXPECT_NE(err().find("no table"), std::string::npos) << err();
  EXPECT_EQ(err().find("internal error"), std::string::npos) << err();
  EXPECT_EQ(run("eval-seg --dataset " + path("scatter")), 2) << out() << err();
  EXPECT_NE(err().find("table"), std::string::npos) << err();
}

}  // namespace
}  // namespace cairn
