// `cairn fit` and `cairn analyze` end to end on crafted files: a rendered scene works (exit 0,
// the table, the JSON keys the issues name); every unusable input gives a clear message naming
// the file and the problem and exit 2; one bad object is marked unfit while the others go on.
#include "apps/cli_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cairn/core/random.h"
#include "cairn/perception/pcd_io.h"
#include "cairn/perception/primitive_fitter.h"
#include "cairn/perception/probabilistic_scene.h"
#include "cairn/perception/scene_loader.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_builder.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;

using testing::readFile;

// A box, an upright cylinder and a sphere on a table, rendered as a Kinect would see them.
PointCloud renderedScene() {
  synthetic::SceneBuilder b;
  b.addBoxOnTable({0.1, 0.08, 0.12}, -0.15, 0.0, 0.3);
  b.addUprightCylinderOnTable(0.035, 0.12, 0.0, 0.05);
  b.addSphereOnTable(0.05, 0.15, 0.0);
  const Eigen::Isometry3d X_WC =
      synthetic::lookAt(Eigen::Vector3d(0.0, -0.6, 0.5), Eigen::Vector3d(0.0, 0.0, 0.05));
  Rng rng(7);
  return synthetic::renderScene(b.scene(), X_WC, synthetic::CameraIntrinsics{},
                                synthetic::RenderOptions{}, rng);
}

class FitAnalyzeCommandTest : public testing::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    if (IsSkipped()) return;
    cloud_ = renderedScene();
    perception::writePcd((root_ / "scene.pcd").string(), cloud_,
                         perception::PcdEncoding::kBinaryCompressed);
    perception::writePcd((root_ / "scene_binary.pcd").string(), cloud_,
                         perception::PcdEncoding::kBinary);
  }


  // Runs `cairn <command> <file>` and expects exit 2 with `needle` and the file name in stderr.
  void expectUnusable(const std::string& command, const std::string& name,
                      const std::string& needle) {
    SCOPED_TRACE(command + " " + name);
    EXPECT_EQ(run(command + " " + path(name)), 2) << out() << err();
    EXPECT_NE(err().find(needle), std::string::npos) << err();
    EXPECT_NE(err().find(name), std::string::npos) << "the message names the file: " << err();
    EXPECT_EQ(err().find("internal error"), std::string::npos) << err();
  }

  PointCloud cloud_;
};

TEST_F(FitAnalyzeCommandTest, FitPrintsTheTableAndWritesTheProbabilisticScene) {
  ASSERT_EQ(run("fit " + path("scene.pcd") + " --iterations 150 --seed 4 --json " +
                path("fit.json")),
            0)
      << err();
  for (const char* column : {"P(box)", "P(cyl)", "P(sph)", "most likely", "spread"}) {
    EXPECT_NE(out().find(column), std::string::npos) << column << "\n" << out();
  }
  EXPECT_NE(out().find(" cm"), std::string::npos) << out();
  const nlohmann::json j = nlohmann::json::parse(readFile(root_ / "fit.json"));
  EXPECT_EQ(j["format"], perception::ProbabilisticScene::kFormat);
  const perception::ProbabilisticScene back = perception::probabilisticSceneFromJson(j);
  ASSERT_EQ(back.objects.size(), 3u);
  for (const auto& o : back.objects) {
    EXPECT_TRUE(o.fit) << o.id;
    EXPECT_GT(o.point_count, 0);
  }
  // The same options give the same document; the analysis reads it back.
  ASSERT_EQ(run("fit " + path("scene_binary.pcd") + " --iterations 150 --seed 4 --json " +
                path("fit2.json")),
            0);
  perception::ProbabilisticScene again =
      perception::probabilisticSceneFromJson(nlohmann::json::parse(readFile(root_ / "fit2.json")));
  EXPECT_NE(again.source, back.source);  // the file names differ, nothing else
  again.source = back.source;
  EXPECT_EQ(toJson(again).dump(), toJson(back).dump());
  ASSERT_EQ(run("analyze " + path("fit.json") + " --method prob -m 20 --json " +
                path("graph.json") + " --dot " + path("graph.dot")),
            0)
      << err();
  const nlohmann::json g = nlohmann::json::parse(readFile(root_ / "graph.json"));
  EXPECT_EQ(g["format"], "cairn-support-graph/1");
  EXPECT_NE(readFile(root_ / "graph.dot").find("digraph"), std::string::npos);
  for (const char* method : {"steq", "steq-sp"}) {
    EXPECT_EQ(run("analyze " + path("scene.pcd") + " --iterations 100 --method " + method), 0)
        << method << err();
    EXPECT_NE(out().find("supporter"), std::string::npos) << out();
  }
}

// The fit kernels' AVX / AVX2 paths and their portable fallbacks compute the same values: the
// same fit, to the last bit, whichever instruction sets CAIRN_SIMD allows (on a CPU without
// AVX2 some of these runs take the same path).
TEST_F(FitAnalyzeCommandTest, VectorAndPortableKernelsGiveTheSameFit) {
  std::string reference;
  for (const char* simd : {"", "avx", "portable"}) {
    SCOPED_TRACE(std::string("CAIRN_SIMD=") + simd);
    if (*simd) {
      ASSERT_EQ(::setenv("CAIRN_SIMD", simd, 1), 0);
    } else {
      ASSERT_EQ(::unsetenv("CAIRN_SIMD"), 0);
    }
    const int rc = run("fit " + path("scene.pcd") + " --iterations 150 --json " + path("simd.json"));
    ::unsetenv("CAIRN_SIMD");
    ASSERT_EQ(rc, 0) << err();
    const std::string fit = toJson(perception::probabilisticSceneFromJson(
                                       nlohmann::json::parse(readFile(root_ / "simd.json"))))
                                .dump();
    if (reference.empty()) {
      reference = fit;
    } else {
      EXPECT_EQ(fit, reference);
    }
  }
}

TEST_F(FitAnalyzeCommandTest, UnusablePcdFilesExitTwoNamingTheFileAndTheProblem) {
  const std::string good = readFile(root_ / "scene_binary.pcd");
  writeText("truncated.pcd", good.substr(0, good.size() / 2));
  const std::string compressed = readFile(root_ / "scene.pcd");
  writeText("truncated_compressed.pcd", compressed.substr(0, compressed.size() - 100));
  const std::string header =
      "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n";
  writeText("counts.pcd", header + "WIDTH 2\nHEIGHT 2\nPOINTS 5\nDATA ascii\n1 2 3 1\n");
  writeText("short_body.pcd",
            header + "WIDTH 4\nHEIGHT 1\nPOINTS 4\nDATA ascii\n1 2 3 1\n1 2 3 1\n");
  writeText("all_nan.pcd", header +
                               "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\nnan nan nan 1\nnan nan "
                               "nan 20\nnan nan nan 20\n");
  writeText("no_x.pcd", "VERSION 0.7\nFIELDS y z label\nSIZE 4 4 4\nTYPE F F U\nCOUNT 1 1 1\n"
                        "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n2 3 1\n");
  writeText("huge.pcd", header + "WIDTH 100000\nHEIGHT 100000\nPOINTS 10000000000\nDATA "
                                 "binary\nabcd");
  writeText("garbage.pcd", std::string(200, '\x07'));
  PointCloud no_labels = cloud_;
  no_labels.labels.clear();
  perception::writePcd(file("no_label.pcd"), no_labels, perception::PcdEncoding::kBinary);
  // No table: every table point (labels 1-9) relabelled as no data.
  PointCloud no_table = cloud_;
  for (auto& l : no_table.labels) {
    if (l < 10) l = 0;
  }
  perception::writePcd(file("no_table.pcd"), no_table, perception::PcdEncoding::kBinary);
  // Only one object and it has 5 points: nothing can be fitted.
  PointCloud tiny = cloud_;
  int kept = 0;
  for (std::size_t i = 0; i < tiny.labels.size(); ++i) {
    if (tiny.labels[i] >= 20 && (tiny.labels[i] != 20 || ++kept > 5)) {
      tiny.labels[i] = 0;
    }
  }
  perception::writePcd(file("tiny_only.pcd"), tiny, perception::PcdEncoding::kBinary);

  for (const std::string command : {"fit", "analyze --method steq -m 5", "plan -m 5"}) {
    expectUnusable(command, "missing.pcd", "no such file");
    expectUnusable(command, "truncated.pcd", "truncated");
    expectUnusable(command, "truncated_compressed.pcd", "truncated");
    expectUnusable(command, "counts.pcd", "POINTS 5 != WIDTH*HEIGHT");
    expectUnusable(command, "short_body.pcd", "too short");
    expectUnusable(command, "all_nan.pcd", "no finite point");
    expectUnusable(command, "no_x.pcd", "no x field");
    expectUnusable(command, "huge.pcd", "exceeds the limit");
    expectUnusable(command, "garbage.pcd", "garbage");
    expectUnusable(command, "no_label.pcd", "label");
    expectUnusable(command, "no_table.pcd", "no table");
    expectUnusable(command, "tiny_only.pcd", "could be fitted");
  }
}

TEST_F(FitAnalyzeCommandTest, OneTinySegmentIsUnfitAndTheOthersGoOn) {
  PointCloud with_tiny = cloud_;
  int added = 0;
  for (std::size_t i = 0; i < with_tiny.labels.size() && added < 5; ++i) {
    if (with_tiny.labels[i] == 0 && std::isfinite(with_tiny.points[i].x())) {
      continue;
    }
    if (with_tiny.labels[i] >= 1 && with_tiny.labels[i] <= 9) {
      with_tiny.labels[i] = 90;  // five table points become object 9
      ++added;
    }
  }
  ASSERT_EQ(added, 5);
  perception::writePcd(file("with_tiny.pcd"), with_tiny, perception::PcdEncoding::kBinary);
  ASSERT_EQ(run("fit " + path("with_tiny.pcd") + " --iterations 100 --json " + path("fit.json")),
            0)
      << err();
  EXPECT_NE(out().find("unfit"), std::string::npos) << out();
  const perception::ProbabilisticScene back =
      perception::probabilisticSceneFromJson(nlohmann::json::parse(readFile(root_ / "fit.json")));
  ASSERT_EQ(back.objects.size(), 4u);
  int fitted = 0;
  for (const auto& o : back.objects) {
    if (o.id == 9) {
      EXPECT_FALSE(o.fit);
      EXPECT_FALSE(o.problem.empty());
    }
    fitted += o.fit ? 1 : 0;
  }
  EXPECT_EQ(fitted, 3);
  EXPECT_EQ(run("analyze " + path("fit.json") + " -m 10"), 0) << err();
  EXPECT_NE(err().find("object 9 not fitted"), std::string::npos) << err();
}

TEST_F(FitAnalyzeCommandTest, BadOptionsAndBadDocumentsExitTwo) {
  EXPECT_EQ(run("fit " + path("scene.pcd") + " --iterations 0"), 2);
  EXPECT_NE(err().find("iterations"), std::string::npos) << err();
  EXPECT_EQ(run("fit " + path("scene.pcd") + " --gravity 1,2"), 2);
  EXPECT_EQ(run("fit " + path("scene.pcd") + " --labels other"), 2);
  EXPECT_EQ(run("analyze " + path("scene.pcd") + " --method magic"), 2);
  EXPECT_NE(err().find("magic"), std::string::npos) << err();
  EXPECT_EQ(run("analyze " + path("scene.pcd") + " -m 0"), 2);
  // The reason reaches the message (it was once read before isValid had set it).
  EXPECT_EQ(run("analyze " + path("scene.pcd") + " --iterations 30 --delta -1"), 2);
  EXPECT_NE(err().find("delta"), std::string::npos) << err();
  writeText("scene.txt", "hello");
  EXPECT_EQ(run("analyze " + path("scene.txt")), 2);
  writeText("broken.json", "{\"format\": ");
  EXPECT_EQ(run("analyze " + path("broken.json")), 2);
  EXPECT_NE(err().find("broken.json"), std::string::npos) << err();
  // A probabilistic scene with a zero-size box.
  ASSERT_EQ(run("fit " + path("scene.pcd") + " --iterations 60 --json " + path("fit.json")), 0);
  nlohmann::json j = nlohmann::json::parse(readFile(root_ / "fit.json"));
  nlohmann::json zero = j;
  bool edited = false;
  for (auto& o : zero["objects"]) {
    if (!edited && o.contains("types") && o["types"].contains("box")) {
      for (int k = 7; k < 10; ++k) o["types"]["box"]["mean"][k] = 0.0;
      edited = true;
    }
  }
  ASSERT_TRUE(edited) << "the rendered box has no box Gaussian";
  writeText("zero.json", zero.dump());
  for (const char* command : {"analyze", "plan"}) {
    EXPECT_EQ(run(std::string(command) + " " + path("zero.json") + " -m 5"), 2) << out() << err();
    EXPECT_NE(err().find("zero.json"), std::string::npos) << command << ": " << err();
    EXPECT_NE(err().find("non-positive"), std::string::npos) << command << ": " << err();
  }
  nlohmann::json empty = j;
  empty["objects"] = nlohmann::json::array();
  writeText("empty.json", empty.dump());
  EXPECT_EQ(run("analyze " + path("empty.json")), 2) << out() << err();
}

}  // namespace
}  // namespace cairn
