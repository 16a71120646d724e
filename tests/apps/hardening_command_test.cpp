// The CLI's bad-input classes of issue 23 (docs/cli-errors.md): each is exit 2 with a message that
// names the option or file and the problem, never "internal error", and an existing output file
// is not touched by a run that fails.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "apps/cli_fixture.h"
#include "cairn/core/random.h"
#include "cairn/perception/pcd_io.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_builder.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;

class HardeningCommandTest : public testing::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    if (IsSkipped()) return;
    synthetic::SceneBuilder b;
    b.addBoxOnTable({0.1, 0.08, 0.12}, -0.12, 0.0, 0.3);
    b.addUprightCylinderOnTable(0.035, 0.12, 0.08, 0.05);
    const Eigen::Isometry3d X_WC =
        synthetic::lookAt(Eigen::Vector3d(0.0, -0.6, 0.5), Eigen::Vector3d(0.0, 0.0, 0.05));
    Rng rng(7);
    const PointCloud cloud = synthetic::renderScene(b.scene(), X_WC, synthetic::CameraIntrinsics{},
                                                    synthetic::RenderOptions{}, rng);
    perception::writePcd(file("scene.pcd"), cloud, perception::PcdEncoding::kBinaryCompressed);
  }

  /// Runs `cairn ARGS`, expects exit 2 and `needle` in stderr, and no "internal error".
  void expectRefused(const std::string& args, const std::string& needle) {
    SCOPED_TRACE(args);
    EXPECT_EQ(run(args), 2) << out() << err();
    EXPECT_NE(err().find(needle), std::string::npos) << err();
    EXPECT_EQ(err().find("internal error"), std::string::npos) << err();
  }
};

TEST_F(HardeningCommandTest, OptionsOutOfRangeAreRefused) {
  const std::string scene = " " + path("scene.pcd");
  expectRefused("analyze" + scene + " --seed -1", "non-negative integer");
  expectRefused("plan" + scene + " --target -2", "--target -2: not an object id");
  expectRefused("schedule" + scene + " --target 0", "--target 0: not an object id");
  expectRefused("analyze" + scene + " -m 2147483647",
                "-m: 2147483647 exceeds the limit of 100000 (cairn::limits::kMaxSamples)");
  expectRefused("check-plan --scene" + scene + " --schedule " + path("none.json") +
                    " -m 2147483647",
                "cairn::limits::kMaxSamples");
}

TEST_F(HardeningCommandTest, DirectoriesGivenAsFilesAreInputErrors) {
  fs::create_directories(file("graph.json"));
  fs::create_directories(file("log.rec"));
  expectRefused("analyze " + path("graph.json"), "graph.json: is a directory");
  expectRefused("plan " + path("graph.json"), "graph.json: is a directory");
  expectRefused("check-plan --log " + path("log.rec"), "log.rec: is a directory");
  expectRefused("schedule " + path("scene.pcd") + " --iterations 40 -m 4 --plan " +
                    path("graph.json"),
                "graph.json: is a directory");
}

TEST_F(HardeningCommandTest, UpperCaseExtensionIsAcceptedEverywhere) {
  fs::copy_file(file("scene.pcd"), file("SCENE.PCD"));
  EXPECT_EQ(run("analyze " + path("SCENE.PCD") + " --method steq --iterations 60"), 0) << err();
  // plan and schedule refused ".PCD" ("expected a .pcd cloud ..."); plan's verdict may be 0 or 1.
  EXPECT_NE(run("plan " + path("SCENE.PCD") + " --iterations 60 -m 8"), 2) << err();
  EXPECT_EQ(err().find("expected a .pcd"), std::string::npos) << err();
}

TEST_F(HardeningCommandTest, ProbWithEverySampleFailedIsUnusableInput) {
  // The example scene read with plain labels has objects 0 and 1: no sample can be analysed
  // (1 is the table's id). steq and plan refuse it; prob said "(no support edges)", exit 0.
  const std::string example = std::string(CAIRN_SOURCE_DIR) + "/examples/scene.pcd";
  expectRefused("analyze '" + example + "' --labels plain --method prob -m 4 --iterations 40",
                "none of the m = 4 sampled scenes could be analysed");
}

TEST_F(HardeningCommandTest, FailedRunsLeaveOutputFilesAlone) {
  writeText("keep.rec", "precious");
  expectRefused("record --out " + path("keep.rec") + " --profile bogus --duration 1",
                "participant profile 'bogus'");
  EXPECT_EQ(testing::readFile(file("keep.rec")), "precious");
  fs::create_directories(file("dir.json"));
  expectRefused("analyze " + path("scene.pcd") + " --method steq --iterations 60 --json " +
                    path("dir.json"),
                "dir.json: is a directory");
  EXPECT_EQ(std::distance(fs::directory_iterator(file("dir.json")), fs::directory_iterator()), 0);
}

}  // namespace
}  // namespace cairn
