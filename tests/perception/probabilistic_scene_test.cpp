// ProbabilisticScene: versioned JSON round trip, malformed documents, concrete scenes.
#include "cairn/perception/probabilistic_scene.h"

#include <gtest/gtest.h>

#include "cairn/core/error.h"

namespace cairn::perception {
namespace {

ProbabilisticScene testScene() {
  ProbabilisticScene s;
  s.source = "learn3.pcd";
  s.table.normal = Eigen::Vector3d(0.0, -0.8, -0.6);
  s.table.offset = 0.7;
  s.table.hull = {Eigen::Vector3d(-0.3, 0.3, 0.8), Eigen::Vector3d(0.3, 0.3, 0.8),
                  Eigen::Vector3d(0.0, 0.6, 1.2)};
  s.gravity = -9.81 * s.table.normal;

  TypeGaussian box;
  box.type = PrimitiveType::kBox;
  box.mean.resize(10);
  box.mean << 0.1, 0.2, 0.9, 0.9, 0.1, 0.3, 0.1, 0.1, 0.12, 0.2;
  box.mean.segment<4>(3).normalize();
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(10, 10) * 0.01;
  box.covariance = a * a.transpose() + 1e-6 * Eigen::MatrixXd::Identity(10, 10);
  box.hypotheses = 123;
  box.effective_samples = 17.25;
  TypeGaussian cyl;
  cyl.type = PrimitiveType::kCylinder;
  cyl.mean.resize(8);
  cyl.mean << 0.0, 0.1, 1.0, 0.0, -0.8, -0.6, 0.04, 0.1;
  Eigen::MatrixXd b = Eigen::MatrixXd::Random(8, 8) * 0.003;
  cyl.covariance = b * b.transpose() + 1e-6 * Eigen::MatrixXd::Identity(8, 8);
  cyl.hypotheses = 40;
  cyl.effective_samples = 3.5;

  ObjectDistribution o2;
  o2.id = 2;
  o2.point_count = 4321;
  o2.fit = true;
  o2.distribution = PrimitiveDistribution({0.9, 0.1, 0.0}, {box, cyl, std::nullopt});
  Cylinder best;
  best.center = Eigen::Vector3d(0.0, 0.1, 1.0);
  best.axis = Eigen::Vector3d(0.0, -0.8, -0.6);
  o2.best = Primitive(best);
  ObjectDistribution o3;
  o3.id = 3;
  o3.point_count = 12;
  o3.fit = false;
  o3.problem = "only 12 points, fewer than 30";
  s.objects = {o2, o3};
  return s;
}

TEST(ProbabilisticScene, JsonRoundTripIsExact) {
  const ProbabilisticScene s = testScene();
  const nlohmann::json j = toJson(s);
  EXPECT_EQ(j["format"], ProbabilisticScene::kFormat);
  const ProbabilisticScene r = probabilisticSceneFromJson(nlohmann::json::parse(j.dump(2)));
  EXPECT_EQ(r.source, s.source);
  EXPECT_EQ(r.table.normal, s.table.normal);
  EXPECT_EQ(r.table.offset, s.table.offset);
  ASSERT_EQ(r.table.hull.size(), 3u);
  EXPECT_EQ(r.table.hull[2], s.table.hull[2]);
  EXPECT_EQ(r.gravity, s.gravity);
  ASSERT_EQ(r.objects.size(), 2u);
  const ObjectDistribution& o = r.objects[0];
  EXPECT_EQ(o.id, 2);
  EXPECT_EQ(o.point_count, 4321);
  EXPECT_TRUE(o.fit);
  EXPECT_EQ(o.distribution.probabilities(), s.objects[0].distribution.probabilities());
  for (PrimitiveType t : {PrimitiveType::kBox, PrimitiveType::kCylinder}) {
    const TypeGaussian& got = *o.distribution.gaussian(t);
    const TypeGaussian& want = *s.objects[0].distribution.gaussian(t);
    EXPECT_EQ(got.mean, want.mean);
    EXPECT_EQ(got.covariance, want.covariance);
    EXPECT_EQ(got.hypotheses, want.hypotheses);
    EXPECT_EQ(got.effective_samples, want.effective_samples);
  }
  EXPECT_FALSE(o.distribution.gaussian(PrimitiveType::kSphere).has_value());
  ASSERT_TRUE(o.best.has_value());
  EXPECT_EQ(o.best->state(), s.objects[0].best->state());
  EXPECT_FALSE(r.objects[1].fit);
  EXPECT_EQ(r.objects[1].problem, s.objects[1].problem);
  // And the second generation is byte-identical.
  EXPECT_EQ(toJson(r).dump(), j.dump());
}

TEST(ProbabilisticScene, MalformedDocumentsAreInputErrors) {
  const nlohmann::json good = toJson(testScene());
  auto expectError = [&](const std::function<void(nlohmann::json&)>& edit, const char* needle) {
    nlohmann::json j = good;
    edit(j);
    try {
      probabilisticSceneFromJson(j);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError([](nlohmann::json& j) { j["format"] = "cairn-probabilistic-scene/2"; }, "format");
  expectError([](nlohmann::json& j) { j.erase("table"); }, "table");
  expectError([](nlohmann::json& j) { j["gravity"] = {0, 0}; }, "gravity");
  expectError([](nlohmann::json& j) { j["objects"] = 3; }, "objects");
  expectError([](nlohmann::json& j) { j["objects"][0]["type_probability"]["box"] = 0.5; }, "sum");
  expectError([](nlohmann::json& j) { j["objects"][0]["types"]["box"]["covariance"][0][0] = -1; },
              "object 2");
  expectError(
      [](nlohmann::json& j) {
        j["objects"][0]["types"]["box"]["mean"] = {1, 2};
      },
      "box mean");
  expectError([](nlohmann::json& j) { j["objects"][0]["types"].erase("cylinder"); }, "cylinder");
  expectError([](nlohmann::json& j) { j["objects"][1]["id"] = 2; }, "repeats");
  expectError([](nlohmann::json& j) { j["objects"][0]["point_count"] = "many"; }, "point_count");
  EXPECT_THROW(probabilisticSceneFromJson(nlohmann::json::array()), InputError);
}

TEST(ProbabilisticScene, ConcreteScenesLeaveOutUnfitObjects) {
  const ProbabilisticScene s = testScene();
  Rng rng(2);
  const Scene sample = s.sample(rng);
  ASSERT_EQ(sample.objects.size(), 1u);
  EXPECT_EQ(sample.objects[0].id, 2);
  EXPECT_EQ(sample.gravity, s.gravity);
  const Scene mean = s.meanScene();
  ASSERT_EQ(mean.objects.size(), 1u);
  EXPECT_EQ(mean.objects[0].primitive.type(), PrimitiveType::kBox);
  const Scene best = s.bestScene();
  ASSERT_EQ(best.objects.size(), 1u);
  EXPECT_EQ(best.objects[0].primitive.type(), PrimitiveType::kCylinder);
}

}  // namespace
}  // namespace cairn::perception
