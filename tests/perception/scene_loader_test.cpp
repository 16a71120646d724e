// Tests of scene loading: label schemes, table, gravity, errors, and all mOSD scenes.
#include "cairn/perception/scene_loader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "cairn/core/error.h"
#include "cairn/perception/pcd_io.h"

namespace cairn::perception {
namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kW = 40, kH = 30;

// An organized cloud of a table y = 0.4 (camera frame, y down: the upward normal is -y) seen
// as a grid, with two boxes standing on it. Labels follow the mOSD scheme; `plain` relabels:
// table 0, object 2 -> 5, object 3 -> 7.
PointCloud makeCloud(bool plain) {
  PointCloud c;
  c.width = kW;
  c.height = kH;
  for (std::uint32_t r = 0; r < kH; ++r) {
    for (std::uint32_t col = 0; col < kW; ++col) {
      const float x = -0.5f + col * (1.0f / (kW - 1));
      const float z = 0.8f + r * (0.8f / (kH - 1));
      Eigen::Vector3f p(x, 0.4f, z);
      std::uint32_t label = 1 + (col % 3);             // table parts 1..3
      if (col >= 5 && col < 12 && r >= 5 && r < 12) {  // box A, 10 cm high, two parts
        p.y() = 0.3f;
        label = (col < 8) ? 20 : 21;
      } else if (col >= 20 && col < 30 && r >= 15 && r < 25) {  // box B
        p.y() = 0.32f;
        label = 30;
      }
      c.points.push_back(p);
      c.labels.push_back(label);
      c.colors.push_back(label * 1000);
    }
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::uint32_t i : {0u, 1u, 2u, 77u}) {
    c.points[i] = Eigen::Vector3f(nan, nan, nan);
    c.labels[i] = 0;
  }
  c.labels[100] = 15;   // not a valid mOSD label
  c.labels[1199] = 40;  // object 4: a single point (on the table plane)
  if (plain) {
    for (auto& l : c.labels) {
      if (l < 10) l = 0;
      if (l == 20 || l == 21) l = 5;
      if (l == 30) l = 7;
      if (l == 40) l = 9;
      if (l == 15) l = 0;
    }
  }
  return c;
}

void expectInputError(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no InputError, expected one containing '" << needle << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(LabelScheme, Names) {
  for (LabelScheme s : {LabelScheme::kMosd, LabelScheme::kPlain, LabelScheme::kNone}) {
    EXPECT_EQ(labelSchemeFromString(toString(s)), s);
  }
  EXPECT_THROW(labelSchemeFromString("MOSD"), InputError);
  EXPECT_THROW(labelSchemeFromString(""), InputError);
}

TEST(SceneLoader, OptionsValidation) {
  SceneLoadOptions o;
  std::string why;
  EXPECT_TRUE(o.isValid(&why));
  o.gravity = Eigen::Vector3d::Zero();
  EXPECT_FALSE(o.isValid(&why));
  o.gravity = Eigen::Vector3d(0, std::nan(""), 0);
  EXPECT_FALSE(o.isValid(&why));
  o.gravity.reset();
  o.min_object_points = -1;
  EXPECT_FALSE(o.isValid(&why));
  o.min_object_points = 0;
  o.table.distance_threshold = -1;
  EXPECT_FALSE(o.isValid(&why));
  expectInputError([&] { makeScene(makeCloud(false), "synthetic", o); }, "synthetic: ");
}

TEST(SceneLoader, MosdScheme) {
  SceneLoadOptions o;
  o.min_object_points = 10;
  SceneLoadReport report;
  const PointCloudScene s = makeScene(makeCloud(false), "synthetic", o, &report);
  EXPECT_EQ(s.source, "synthetic");
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].id, 2);
  EXPECT_EQ(s.objects[0].points.size(), 49u);  // parts 20 and 21 merged
  EXPECT_EQ(s.objects[1].id, 3);
  EXPECT_EQ(s.objects[1].points.size(), 100u);
  EXPECT_EQ(s.objects[2].id, 4);  // below min_object_points, kept and reported
  EXPECT_EQ(s.objects[2].points.size(), 1u);
  EXPECT_EQ(report.small_objects, std::vector<int>{4});
  for (const ObjectPoints& obj : s.objects) {
    ASSERT_EQ(obj.pixel.size(), obj.points.size());
    for (std::size_t k = 0; k < obj.points.size(); ++k) {
      EXPECT_EQ(s.cloud.points[obj.pixel[k]], obj.points[k]);
      EXPECT_EQ(s.cloud.labels[obj.pixel[k]] / 10, static_cast<std::uint32_t>(obj.id));
    }
  }
  EXPECT_EQ(report.non_finite_points, 4u);
  EXPECT_EQ(report.invalid_label_points, 1u);
  EXPECT_EQ(s.table_points.size(), kW * kH - 4 - 1 - 49 - 100 - 1);
  // Table y = 0.4 with upward normal -y; gravity 9.81 along +y.
  EXPECT_NEAR(s.table.normal.y(), -1.0, 1e-6);
  EXPECT_NEAR(s.table.height(Eigen::Vector3d(0, 0.4, 1)), 0.0, 1e-6);
  EXPECT_NEAR((s.gravity - Eigen::Vector3d(0, 9.81, 0)).norm(), 0.0, 1e-5);
  EXPECT_GE(s.table.hull.size(), 4u);
  bool warned_invalid = false;
  for (const auto& w : report.warnings) warned_invalid |= w.find("10..19") != std::string::npos;
  EXPECT_TRUE(warned_invalid);
  EXPECT_EQ(s.cloud.points.size(), kW * kH);
}

TEST(SceneLoader, PlainScheme) {
  SceneLoadOptions o;
  o.labels = LabelScheme::kPlain;
  const PointCloudScene s = makeScene(makeCloud(true), "plain", o);
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].id, 5);
  EXPECT_EQ(s.objects[0].points.size(), 49u);
  EXPECT_EQ(s.objects[1].id, 7);
  EXPECT_EQ(s.objects[2].id, 9);
  EXPECT_NEAR(s.table.normal.y(), -1.0, 1e-6);
  EXPECT_NEAR(s.table.offset, 0.4, 1e-6);
  EXPECT_EQ(s.table_points.size(), kW * kH - 4 - 49 - 100 - 1);  // incl. the ex-15 point
}

TEST(SceneLoader, PlainSchemeFallsBackToAllPoints) {
  // Only 20 unlabelled points; most of the table was labelled as object 8. The plane is fitted to
  // all points, object 8 keeps its points, and the table is the unlabelled points on the plane.
  PointCloud c = makeCloud(true);
  int unlabelled = 0;
  for (std::size_t i = 0; i < c.labels.size(); ++i) {
    if (c.labels[i] == 0 && c.points[i].allFinite() && unlabelled++ >= 20) c.labels[i] = 8;
  }
  SceneLoadOptions o;
  o.labels = LabelScheme::kPlain;
  SceneLoadReport report;
  const PointCloudScene s = makeScene(c, "fallback", o, &report);
  EXPECT_NEAR(s.table.normal.y(), -1.0, 1e-6);
  EXPECT_NEAR(s.table.offset, 0.4, 1e-6);
  EXPECT_EQ(s.table_points.size(), 20u);
  ASSERT_EQ(s.objects.size(), 4u);
  EXPECT_EQ(s.objects[2].id, 8);
  EXPECT_EQ(s.objects[2].points.size(), kW * kH - 4 - 49 - 100 - 1 - 20);
  EXPECT_FALSE(report.warnings.empty());
}

TEST(SceneLoader, GivenGravityAndNoneScheme) {
  SceneLoadOptions o;
  o.gravity = Eigen::Vector3d(0, 0, -9.81);
  EXPECT_EQ(makeScene(makeCloud(false), "g", o).gravity, Eigen::Vector3d(0, 0, -9.81));
  // kNone: the labels are ignored and the cloud is segmented (sparse grid: Euclidean, 3 cm).
  o.gravity.reset();
  o.labels = LabelScheme::kNone;
  o.segmentation.method = SegmentationMethod::kEuclidean;
  o.segmentation.cluster_tolerance = 0.03;
  o.segmentation.min_segment_points = 20;
  const PointCloudScene s = makeScene(makeCloud(false), "none", o);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].id, 2);
  EXPECT_EQ(s.objects[0].points.size(), 49u);
  EXPECT_EQ(s.objects[1].id, 3);
  EXPECT_EQ(s.objects[1].points.size(), 100u);
  EXPECT_NEAR(s.table.normal.y(), -1.0, 1e-6);
  o.segmentation.min_segment_points = 0;
  expectInputError([&] { makeScene(makeCloud(false), "none", o); }, "min_segment_points");
}

TEST(SceneLoader, Errors) {
  SceneLoadOptions o;
  // No labels for a labelled scheme.
  PointCloud unlabelled = makeCloud(false);
  unlabelled.labels.clear();
  expectInputError([&] { makeScene(unlabelled, "nolabels", o); }, "needs a label field");
  // No table labels: no table.
  PointCloud no_table = makeCloud(false);
  for (auto& l : no_table.labels) {
    if (l < 10) l = 0;
  }
  expectInputError([&] { makeScene(no_table, "notable", o); }, "no table");
  // Inconsistent sizes.
  PointCloud bad = makeCloud(false);
  bad.width = 7;
  expectInputError([&] { makeScene(bad, "bad", o); }, "width*height");
  bad = makeCloud(false);
  bad.labels.pop_back();
  expectInputError([&] { makeScene(bad, "bad", o); }, "labels for");
  expectInputError([&] { makeScene(PointCloud{}, "empty", o); }, "no points");
  // All NaN.
  PointCloud nan_cloud = makeCloud(false);
  for (auto& p : nan_cloud.points) p.setConstant(std::numeric_limits<float>::quiet_NaN());
  expectInputError([&] { makeScene(nan_cloud, "nan", o); }, "no finite point");
  // Plain labels too large for an id.
  PointCloud big = makeCloud(true);
  big.labels[500] = 4000000000u;
  SceneLoadOptions plain;
  plain.labels = LabelScheme::kPlain;
  expectInputError([&] { makeScene(big, "big", plain); }, "does not fit an object id");
  // Missing file.
  expectInputError([&] { loadScene("/nonexistent/scene.pcd", o); }, "no such file");
}

TEST(SceneLoader, LoadsAWrittenFile) {
  const fs::path file =
      fs::temp_directory_path() / ("cairn_scene_loader_" + std::to_string(::getpid()) + ".pcd");
  writePcd(file.string(), makeCloud(false), PcdEncoding::kBinaryCompressed);
  const PointCloudScene s = loadScene(file.string(), SceneLoadOptions{});
  fs::remove(file);
  EXPECT_EQ(s.source, file.string());
  EXPECT_EQ(s.objects.size(), 3u);
  EXPECT_TRUE(s.cloud.isOrganized());
}

TEST(SceneLoaderMosd, AllScenesHaveAnUpwardTableAndTheAnnotatedObjects) {
  const fs::path root = fs::path(CAIRN_SHARED_DIR) / "datasets" / "mosd";
  if (!fs::exists(root / "support.json")) GTEST_SKIP() << "mOSD dataset not found at " << root;
  std::ifstream in(root / "support.json");
  const nlohmann::json gt = nlohmann::json::parse(in);
  std::map<std::string, fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.path().extension() == ".pcd") files[e.path().stem().string()] = e.path();
  }
  ASSERT_EQ(gt.at("scenes").size(), 62u);
  for (const auto& [name, scene_gt] : gt.at("scenes").items()) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(files.count(name));
    SceneLoadReport report;
    const PointCloudScene s = loadScene(files[name].string(), SceneLoadOptions{}, &report);
    EXPECT_LT(s.table.normal.y(), -0.5) << s.table.normal.transpose();
    EXPECT_TRUE(s.table.problem().empty()) << s.table.problem();
    EXPECT_GE(s.table.hull.size(), 3u);
    EXPECT_NEAR(s.gravity.norm(), 9.81, 1e-9);
    EXPECT_GT(s.gravity.y(), 0);
    std::set<int> ids;
    for (const auto& o : s.objects) {
      ids.insert(o.id);
      if (s.cloud.isOrganized()) {
        EXPECT_GE(o.pixel.front(), 0);
      } else {
        EXPECT_EQ(o.pixel.front(), -1);
      }
      // Objects stand on the table: most of their points are above it.
      int above = 0;
      for (const auto& p : o.points) above += s.table.height(p.cast<double>()) > -0.01;
      EXPECT_GT(above, 0.9 * o.points.size()) << "object " << o.id;
    }
    const std::set<int> expected = scene_gt.at("objects").get<std::set<int>>();
    EXPECT_EQ(ids, expected);
  }
}

}  // namespace
}  // namespace cairn::perception
