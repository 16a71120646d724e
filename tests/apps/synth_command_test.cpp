// `cairn synth` end to end: exit codes and messages for bad arguments, the files it writes (PCD,
// ground truth, true primitives) read back with cairn's own readers, and the same seed giving
// byte-identical files.
#include "apps/cli_fixture.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "cairn/core/json.h"
#include "cairn/eval/support_ground_truth.h"
#include "cairn/perception/pcd_io.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;

using testing::readFile;

using SynthCommandTest = testing::CliTest;

TEST_F(SynthCommandTest, BadArgumentsExitWithTwoAndSayWhy) {
  EXPECT_EQ(run("synth --scenes 2 --objects 5..3 --out '" + (root_ / "a").string() + "'"), 2);
  EXPECT_NE(err().find("MIN (5) is greater than MAX (3)"), std::string::npos) << err();
  EXPECT_EQ(run("synth --scenes 0 --out '" + (root_ / "a").string() + "'"), 2);
  EXPECT_NE(err().find("--scenes"), std::string::npos) << err();
  EXPECT_EQ(run("synth --scenes 1 --objects two --out '" + (root_ / "a").string() + "'"), 2);
  EXPECT_NE(err().find("--objects"), std::string::npos) << err();
  // A directory that cannot be made: below a regular file.
  std::ofstream(root_ / "file") << "x";
  EXPECT_EQ(run("synth --scenes 1 --out '" + (root_ / "file" / "sub").string() + "'"), 2);
  EXPECT_NE(err().find("cannot create the output directory"), std::string::npos) << err();
  // An existing directory that cannot be written (a read-only file system; root ignores
  // permission bits, so a chmod-ed folder would not do).
  if (fs::is_directory("/proc/self")) {
    EXPECT_EQ(run("synth --scenes 1 --out /proc/self"), 2);
    EXPECT_NE(err().find("/proc/self: the output directory is not writable"), std::string::npos)
        << err();
  }
  EXPECT_EQ(run("synth --scenes -3 --out '" + (root_ / "a").string() + "'"), 2);
  EXPECT_EQ(run("synth --scenes 1 --objects 0..3 --out '" + (root_ / "a").string() + "'"), 2);
  EXPECT_NE(err().find("MIN must be at least 1"), std::string::npos) << err();
  EXPECT_FALSE(fs::exists(root_ / "a" / "support.json"));  // nothing written on bad input
  EXPECT_EQ(run("synth --scenes 1"), 2);  // --out is required
  EXPECT_EQ(run("synth --help"), 0);
  EXPECT_NE(out().find("--objects"), std::string::npos);
}

TEST_F(SynthCommandTest, WritesReadableFilesAndIsReproducible) {
  const fs::path a = root_ / "a", b = root_ / "b", c = root_ / "c";
  ASSERT_EQ(run("synth --scenes 2 --seed 7 --objects 2..4 --out '" + a.string() + "'"), 0) << err();
  const nlohmann::json summary = nlohmann::json::parse(out());
  EXPECT_EQ(summary["scenes"], 2);
  ASSERT_EQ(run("synth --scenes 2 --seed 7 --objects 2..4 --out '" + b.string() + "'"), 0) << err();
  ASSERT_EQ(run("synth --scenes 2 --seed 8 --objects 2..4 --out '" + c.string() + "'"), 0) << err();

  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(a))
    names.insert(entry.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"support.json", "support_transitive.json", "synth000.pcd",
                                          "synth000.json", "synth001.pcd", "synth001.json"}));
  for (const std::string& name : names) {
    EXPECT_EQ(readFile(a / name), readFile(b / name)) << name << " differs for the same seed";
  }
  EXPECT_NE(readFile(a / "synth000.pcd"), readFile(c / "synth000.pcd"));

  // The ground truth reads with the mOSD reader; the clouds' labels name exactly its objects.
  const eval::SupportGroundTruth truth =
      eval::supportGroundTruthFromJson(nlohmann::json::parse(readFile(a / "support.json")));
  const eval::SupportGroundTruth closure = eval::supportGroundTruthFromJson(
      nlohmann::json::parse(readFile(a / "support_transitive.json")));
  ASSERT_EQ(truth.scenes.size(), 2u);
  for (const auto& [name, scene] : truth.scenes) {
    EXPECT_GE(scene.objects.size(), 2u);
    EXPECT_LE(scene.objects.size(), 4u);
    EXPECT_GE(closure.scenes.at(name).support.size(), scene.support.size());
    const PointCloud cloud = perception::readPcd((a / (name + ".pcd")).string());
    EXPECT_EQ(cloud.width, 640u);
    EXPECT_EQ(cloud.height, 480u);
    std::set<int> labelled;
    bool table = false;
    for (std::uint32_t label : cloud.labels) {
      if (label >= 20) labelled.insert(static_cast<int>(label / 10));
      table = table || label == 1;
    }
    EXPECT_TRUE(table);
    EXPECT_EQ(labelled, std::set<int>(scene.objects.begin(), scene.objects.end())) << name;
    // The true primitives, in the camera frame of the cloud.
    const nlohmann::json j = nlohmann::json::parse(readFile(a / (name + ".json")));
    const Scene scene_C = sceneFromJson(j.at("scene"));
    EXPECT_EQ(scene_C.objects.size(), scene.objects.size());
    // The table plane passes through the cloud's table points.
    int checked = 0;
    for (std::size_t i = 0; i < cloud.points.size(); i += 97) {
      if (cloud.labels[i] != 1u) continue;
      EXPECT_LT(std::abs(scene_C.table.height(cloud.points[i].cast<double>())), 0.03);
      ++checked;
    }
    EXPECT_GT(checked, 100);
  }
}

}  // namespace
}  // namespace cairn
