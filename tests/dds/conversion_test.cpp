// Round trips and validation of the DDS conversions (cairn::dds), including the CDR wire form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <limits>

#include "cairn/core/error.h"
#include "cairn/dds/cloud_conversion.h"
#include "cairn/dds/graph_conversion.h"
#include "cairn/dds/message_header.h"
#include "cairn/dds/plan_conversion.h"
#include "cairn/reasoning/support_graph_io.h"
#include "cairn_msgs/msg/RemovalPlanPubSubTypes.h"
#include "cairn_msgs/msg/SupportGraphPubSubTypes.h"
#include "example_header.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"

namespace cairn::dds {
namespace {

namespace pf = sensor_msgs::msg::PointField_Constants;

// Serializes with the generated type support and reads it back: what a DDS peer would receive.
template <class PubSubType>
typename PubSubType::type throughCdr(const typename PubSubType::type& in) {
  PubSubType type;
  auto* data = const_cast<typename PubSubType::type*>(&in);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  EXPECT_TRUE(type.serialize(data, &payload));
  typename PubSubType::type out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

template <class F>
void expectInputError(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no InputError; expected one mentioning '" << needle << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message '" << e.what() << "' does not mention '" << needle << "'";
  }
}

using testing::header;

// ------------------------------------------------------------------------------------- header
TEST(HeaderConversion, RoundTripIncludingNegativeStamps) {
  for (std::int64_t ns : {std::int64_t{0}, std::int64_t{1'700'000'000'123'456'789},
                          std::int64_t{-1}, std::int64_t{-1'500'000'000}}) {
    MessageHeader h = header(42);
    h.stamp_ns = ns;
    const auto msg = toMsg(h);
    EXPECT_LT(msg.stamp().nanosec(), 1'000'000'000u);
    const MessageHeader back = fromMsg(msg, MessageLimits{});
    EXPECT_EQ(back.stamp_ns, ns);
    EXPECT_EQ(back.scene_seq, 42u);
    EXPECT_EQ(back.source, h.source);
    EXPECT_EQ(back.frame_id, kCameraFrame);
  }
}

TEST(HeaderConversion, RejectsBadNanosecondsAndLongStrings) {
  cairn_msgs::msg::Header msg = toMsg(header(1));
  msg.stamp().nanosec(1'000'000'000u);
  expectInputError([&] { fromMsg(msg, MessageLimits{}); }, "nanosec");
  msg = toMsg(header(1));
  msg.source(std::string(100, 'x'));
  MessageLimits limits;
  limits.max_string = 10;
  expectInputError([&] { fromMsg(msg, limits); }, "source");
}

// -------------------------------------------------------------------------------------- cloud
PointCloud organizedCloud() {
  PointCloud c;
  c.width = 4;
  c.height = 3;
  for (std::uint32_t i = 0; i < c.width * c.height; ++i) {
    c.points.emplace_back(0.01f * i, -0.02f * i, 0.8f + 0.001f * i);
    c.colors.push_back(0x00102030u + i);
    c.labels.push_back(i < 6 ? 1u : 20u + i);
  }
  c.points[5] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  return c;
}

void expectSameCloud(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(a.points[i][k])) {
        EXPECT_TRUE(std::isnan(b.points[i][k]));
      } else {
        EXPECT_EQ(a.points[i][k], b.points[i][k]);
      }
    }
  }
  EXPECT_EQ(a.colors, b.colors);
  EXPECT_EQ(a.labels, b.labels);
}

TEST(CloudConversion, RoundTripOrganizedWithColoursAndLabels) {
  const PointCloud cloud = organizedCloud();
  const auto msg = throughCdr<sensor_msgs::msg::PointCloud2PubSubType>(toMsg(cloud, header(7)));
  EXPECT_EQ(msg.point_step(), 20u);
  EXPECT_EQ(msg.row_step(), 80u);
  EXPECT_FALSE(msg.is_dense());
  ASSERT_EQ(msg.fields().size(), 5u);
  EXPECT_EQ(msg.fields()[3].name(), "rgb");
  EXPECT_EQ(msg.fields()[4].name(), "label");
  MessageHeader h;
  expectSameCloud(cloud, fromMsg(msg, MessageLimits{}, &h));
  EXPECT_EQ(h.stamp_ns, header(7).stamp_ns);
  EXPECT_EQ(h.frame_id, kCameraFrame);
}

TEST(CloudConversion, RoundTripWithoutColoursOrLabels) {
  PointCloud cloud = organizedCloud();
  cloud.colors.clear();
  cloud.labels.clear();
  const auto msg = toMsg(cloud, header(1));
  EXPECT_EQ(msg.fields().size(), 3u);
  EXPECT_EQ(msg.point_step(), 12u);
  expectSameCloud(cloud, fromMsg(msg, MessageLimits{}));
}

// A ROS-style cloud written by hand: big-endian, FLOAT64 coordinates, padding, UINT16 labels,
// an extra field, row padding.
TEST(CloudConversion, ReadsForeignLayouts) {
  sensor_msgs::msg::PointCloud2 msg;
  msg.width(2);
  msg.height(1);
  msg.is_bigendian(true);
  auto field = [](const char* name, std::uint32_t offset, std::uint8_t type) {
    sensor_msgs::msg::PointField f;
    f.name(name);
    f.offset(offset);
    f.datatype(type);
    f.count(1);
    return f;
  };
  msg.fields({field("intensity", 0, pf::FLOAT32), field("x", 8, pf::FLOAT64),
              field("y", 16, pf::FLOAT64), field("z", 24, pf::FLOAT64),
              field("label", 32, pf::UINT16), field("rgba", 36, pf::UINT32)});
  msg.point_step(40);
  msg.row_step(88);  // 8 bytes of row padding
  msg.data().assign(88, 0);
  auto putBE = [&](std::size_t at, std::uint64_t v, int size) {
    for (int i = 0; i < size; ++i) msg.data()[at + i] = static_cast<std::uint8_t>(v >> (8 * (size - 1 - i)));
  };
  const double xyz[2][3] = {{0.5, -0.25, 1.0}, {0.125, 0.0, 2.0}};
  for (int p = 0; p < 2; ++p) {
    for (int k = 0; k < 3; ++k) {
      std::uint64_t bits;
      std::memcpy(&bits, &xyz[p][k], 8);
      putBE(40 * p + 8 + 8 * k, bits, 8);
    }
    putBE(40 * p + 32, 30 + p, 2);
    putBE(40 * p + 36, 0xFF00AA00u + p, 4);
  }
  const PointCloud c = fromMsg(msg, MessageLimits{});
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(0.125f, 0.0f, 2.0f));
  EXPECT_EQ(c.points[0], Eigen::Vector3f(0.5f, -0.25f, 1.0f));
  EXPECT_EQ(c.labels, (std::vector<std::uint32_t>{30, 31}));
  EXPECT_EQ(c.colors, (std::vector<std::uint32_t>{0x0000AA00u, 0x0000AA01u}));
}

TEST(CloudConversion, RejectsMalformedSamples) {
  const auto good = toMsg(organizedCloud(), header(1));
  const MessageLimits limits;
  {
    auto m = good;
    m.data().pop_back();
    expectInputError([&] { fromMsg(m, limits); }, "data has");
  }
  {
    auto m = good;
    m.fields().erase(m.fields().begin() + 2);
    expectInputError([&] { fromMsg(m, limits); }, "'z' is missing");
  }
  {
    auto m = good;
    m.fields()[1].name("x");
    expectInputError([&] { fromMsg(m, limits); }, "appears twice");
  }
  {
    auto m = good;
    m.fields()[4].offset(18);
    expectInputError([&] { fromMsg(m, limits); }, "outside point_step");
  }
  {
    auto m = good;
    m.fields()[0].datatype(pf::UINT32);
    expectInputError([&] { fromMsg(m, limits); }, "FLOAT32 or FLOAT64");
  }
  {
    auto m = good;
    m.fields()[4].datatype(pf::INT32);
    std::memset(m.data().data() + 16, 0xFF, 4);  // label of point 0 = -1
    expectInputError([&] { fromMsg(m, limits); }, "negative");
  }
  {
    auto m = good;
    m.row_step(10);
    expectInputError([&] { fromMsg(m, limits); }, "row_step");
  }
  {
    auto m = good;
    m.width(0);
    expectInputError([&] { fromMsg(m, limits); }, "no points");
  }
  {
    MessageLimits small;
    small.max_points = 5;
    expectInputError([&] { fromMsg(good, small); }, "more than the limit");
  }
  {
    PointCloud nan = organizedCloud();
    for (auto& p : nan.points) p = Eigen::Vector3f::Constant(std::nanf(""));
    expectInputError([&] { fromMsg(toMsg(nan, header(1)), limits); }, "no point is finite");
  }
}

// -------------------------------------------------------------------------------------- graph
perception::TypeGaussian gaussian(PrimitiveType type, const Eigen::VectorXd& mean,
                                  double variance) {
  perception::TypeGaussian g;
  g.type = type;
  g.mean = mean;
  const int n = static_cast<int>(mean.size());
  g.covariance = Eigen::MatrixXd::Identity(n, n) * variance;
  g.covariance(0, 1) = g.covariance(1, 0) = 0.3 * variance;  // not diagonal: layout matters
  g.hypotheses = 17;
  g.effective_samples = 6.5;
  return g;
}

perception::ProbabilisticScene exampleScene() {
  perception::ProbabilisticScene s;
  s.source = "test";
  s.table.normal = Eigen::Vector3d(0, -1, 0);
  s.table.offset = 0.7;
  s.table.hull = {{-0.5, 0.7, 0.5}, {0.5, 0.7, 0.5}, {0.5, 0.7, 1.5}, {-0.5, 0.7, 1.5}};
  s.gravity = Eigen::Vector3d(0, 9.81, 0);
  Eigen::VectorXd box(10), cyl(8), sphere(4);
  box << 0.0, 0.65, 1.0, 1, 0, 0, 0, 0.1, 0.1, 0.1;
  cyl << 0.0, 0.55, 1.0, 0, 1, 0, 0.04, 0.1;
  sphere << 0.2, 0.66, 1.0, 0.04;
  perception::ObjectDistribution a;
  a.id = 2;
  a.point_count = 900;
  a.fit = true;
  a.distribution = perception::PrimitiveDistribution(
      {0.75, 0.25, 0.0}, {gaussian(PrimitiveType::kBox, box, 1e-5),
                          gaussian(PrimitiveType::kCylinder, cyl, 2e-5), std::nullopt});
  a.best = Primitive::fromState(PrimitiveType::kBox, box);
  perception::ObjectDistribution b;
  b.id = 3;
  b.point_count = 400;
  b.fit = true;
  b.distribution = perception::PrimitiveDistribution(
      {0.0, 0.0, 1.0},
      {std::nullopt, std::nullopt, gaussian(PrimitiveType::kSphere, sphere, 1e-6)});
  perception::ObjectDistribution c;
  c.id = 5;
  c.point_count = 12;
  c.fit = false;
  c.problem = "too few points";
  s.objects = {a, b, c};
  return s;
}

reasoning::SupportGraph exampleGraph() {
  reasoning::SupportGraph g;
  g.scene = exampleScene();
  g.objects = {2, 3};
  g.method = reasoning::SupportMethod::kSupportPolygon;
  g.samples = 4;
  g.seed = 99;
  g.failed_samples = 1;
  g.lp_failures = 1;
  g.edges = {{kTableId, 2, 1.0, 3}, {kTableId, 3, 2.0 / 3, 2}, {2, 3, 1.0 / 3, 1}};
  g.setSampleEdges({{{kTableId, 2}, {kTableId, 3}},
                    {{kTableId, 2}, {2, 3}},
                    {{kTableId, 2}, {kTableId, 3}},
                    {}});
  g.warnings = {"sample 3: LP failed"};
  return g;
}

TEST(GraphConversion, RoundTripThroughCdrKeepsEverything) {
  const reasoning::SupportGraph graph = exampleGraph();
  const auto msg =
      throughCdr<cairn_msgs::msg::SupportGraphPubSubType>(toMsg(graph, header(1234)));
  EXPECT_EQ(msg.objects()[0].label(), "box");
  EXPECT_EQ(msg.objects()[2].label(), "unfit");
  ASSERT_EQ(msg.objects()[0].gaussians().size(), 2u);
  EXPECT_EQ(msg.objects()[0].gaussians()[1].dimension(), 8u);
  const GraphMessage back = fromMsg(msg, MessageLimits{});
  EXPECT_EQ(back.header.scene_seq, 1234u);
  EXPECT_EQ(back.graph.scene.source, "examples/scene.pcd");
  reasoning::SupportGraph expected = graph;
  expected.scene.source = "examples/scene.pcd";
  EXPECT_EQ(toJson(back.graph, true), toJson(expected, true));
  EXPECT_EQ(back.graph.sample_edges, graph.sample_edges);
  EXPECT_TRUE(back.graph.scene.objects[0].best.has_value());
}

TEST(GraphConversion, RejectsMalformedSamples) {
  const auto good = toMsg(exampleGraph(), header(1));
  const MessageLimits limits;
  auto reject = [&](auto mutate, const std::string& needle) {
    auto m = good;
    mutate(m);
    expectInputError([&] { fromMsg(m, limits); }, needle);
  };
  reject([](auto& m) { m.objects()[0].gaussians()[0].mean()[2] = std::nan(""); }, "not finite");
  reject([](auto& m) { m.objects()[0].gaussians()[0].dimension(8); }, "dimension");
  reject([](auto& m) { m.objects()[0].gaussians()[0].covariance().pop_back(); }, "covariance");
  reject([](auto& m) { m.objects()[0].gaussians()[1].type(0); }, "appears twice");
  reject([](auto& m) { m.objects()[0].gaussians()[0].type(7); }, "unknown primitive type");
  reject([](auto& m) { m.objects()[0].type_probability({0.5, 0.25, 0.0}); }, "object 2");
  reject([](auto& m) { m.objects()[1].id(2); }, "not sorted");
  reject([](auto& m) { m.edges()[2].supporter(9); }, "unknown supporter id 9");
  reject([](auto& m) { m.edges()[1].supported(5); }, "unknown supported id 5");
  reject([](auto& m) { m.object_ids().push_back(8); }, "unknown id 8");
  reject([](auto& m) { m.edges()[0].probability(1.5); }, "not in [0, 1]");
  reject([](auto& m) { std::swap(m.edges()[0], m.edges()[1]); }, "not sorted");
  reject([](auto& m) { m.sample_edge_indices()[0] = 3; }, "outside the edge list");
  reject([](auto& m) { m.sample_edge_offsets().pop_back(); }, "samples + 1");
  reject([](auto& m) { m.table().normal().y(-2.0); }, "table");
  reject([](auto& m) { m.gravity().x(std::nan("")); }, "gravity");
  reject([](auto& m) { m.method("guess"); }, "unknown 'guess'");
  reject([](auto& m) { m.objects()[2].type_probability({1.0, 0.0, 0.0}); }, "unfit");
  MessageLimits small;
  small.max_objects = 2;
  expectInputError([&] { fromMsg(good, small); }, "more than the limit");
}

// The packed index of entry (r, c) of a symmetric n x n matrix sent as its upper triangle row
// by row (TypeGaussian.idl); (r, c) and (c, r) are the same value.
std::size_t packedIndex(int n, int r, int c) {
  if (r > c) std::swap(r, c);
  return static_cast<std::size_t>(r * n - r * (r - 1) / 2 + (c - r));
}

// The wire layout of a covariance: the upper triangle row by row, n (n + 1) / 2 values; read
// back as a symmetric matrix.
TEST(GraphConversion, CovarianceTravelsAsThePackedUpperTriangle) {
  const reasoning::SupportGraph graph = exampleGraph();
  const auto msg = toMsg(graph, header(1));
  const auto& box = msg.objects()[0].gaussians()[0];
  const auto& cylinder = msg.objects()[0].gaussians()[1];
  const auto& sphere = msg.objects()[1].gaussians()[0];
  ASSERT_EQ(box.covariance().size(), 55u);
  EXPECT_EQ(cylinder.covariance().size(), 36u);
  EXPECT_EQ(sphere.covariance().size(), 10u);
  const Eigen::MatrixXd& c =
      graph.scene.objects[0].distribution.gaussian(PrimitiveType::kBox)->covariance;
  for (int r = 0; r < 10; ++r)
    for (int k = r; k < 10; ++k) EXPECT_EQ(box.covariance()[packedIndex(10, r, k)], c(r, k));
  EXPECT_EQ(box.covariance()[1], c(0, 1));  // (0, 1) right after (0, 0)
  EXPECT_EQ(box.covariance()[10], c(1, 1));  // row 1 starts on the diagonal

  auto m = msg;
  m.objects()[0].gaussians()[0].covariance()[packedIndex(10, 2, 6)] = 1e-7;
  const GraphMessage back = fromMsg(m, MessageLimits{});
  const auto& g = back.graph.scene.objects[0].distribution.gaussian(PrimitiveType::kBox);
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->covariance(2, 6), 1e-7);
  EXPECT_EQ(g->covariance(6, 2), 1e-7);
  EXPECT_EQ(g->covariance(0, 1), c(0, 1));
  EXPECT_EQ(g->covariance(1, 0), c(0, 1));

  auto full = msg;
  full.objects()[0].gaussians()[0].covariance().resize(100, 0.0);  // the full matrix: refused
  expectInputError([&] { fromMsg(full, MessageLimits{}); }, "upper triangle, 55");
}

// Covariances: positive semi-definite (within 1e-9 relative) or rejected (symmetric by the
// wire layout); the cheap O(n^2) checks (negative diagonal, a 2x2 minor) and the full test (an
// indefinite matrix whose 2x2 minors are all fine) both name the problem; a rank-deficient PSD
// one is accepted.
TEST(GraphConversion, RejectsBadCovariancesAcceptsSemiDefinite) {
  const auto good = toMsg(exampleGraph(), header(1));
  const MessageLimits limits;
  constexpr int n = 10;  // object 2's box Gaussian, variance 1e-5, (0, 1) = 0.3e-5
  auto at = [](auto& m, int r, int c) -> double& {
    return m.objects()[0].gaussians()[0].covariance()[packedIndex(n, r, c)];
  };
  auto reject = [&](auto mutate, const std::string& needle) {
    auto m = good;
    mutate(m);
    expectInputError([&] { fromMsg(m, limits); }, needle);
  };
  reject([&](auto& m) { at(m, 3, 3) = -1e-6; }, "positive semi-definite");
  reject([&](auto& m) { at(m, 0, 1) = at(m, 1, 0) = 2e-5; }, "positive semi-definite");
  reject(
      [&](auto& m) {
        // [[1, .9, -.9], [.9, 1, .9], [-.9, .9, 1]] * 1e-5 on states 2..4: eigenvalue -0.8e-5
        // along (1, -1, 1), while every 2x2 minor is positive.
        const double b[3][3] = {{1, 0.9, -0.9}, {0.9, 1, 0.9}, {-0.9, 0.9, 1}};
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) at(m, 2 + r, 2 + c) = 1e-5 * b[r][c];
      },
      "positive semi-definite");
  reject([&](auto& m) { at(m, 5, 7) = at(m, 7, 5) = std::nan(""); }, "not finite");

  auto m = good;
  Eigen::VectorXd v(n);
  v << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10;
  const Eigen::MatrixXd rank_one = 1e-7 * v * v.transpose();
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) at(m, r, c) = rank_one(r, c);
  const GraphMessage back = fromMsg(m, limits);
  const auto& g = back.graph.scene.objects[0].distribution.gaussian(PrimitiveType::kBox);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR((g->covariance - rank_one).cwiseAbs().maxCoeff(), 0.0, 1e-18);
}

// ---------------------------------------------------------------------------------------- plan
reasoning::RemovalPlan examplePlan() {
  reasoning::RemovalPlan p;
  p.task = reasoning::RemovalTask::retrieve(3);
  p.objects = {2, 3, 4};
  reasoning::RemovalStep s1;
  s1.remove = 4;
  s1.brace = {2};
  s1.risk = 0.05;
  s1.safe = true;
  s1.reason = "4 rests on 2; brace 2";
  s1.would_move = {2};
  s1.would_move_probability = {0.4};
  s1.at_risk = {3};
  s1.at_risk_probability = {0.05};
  reasoning::RemovalStep s2;
  s2.remove = 3;
  s2.release = {2};
  s2.risk = 0.0;
  p.steps = {s1, s2};
  p.complete = true;
  p.epsilon = 0.1;
  p.hands = 2;
  p.samples = 200;
  p.seed = 7;
  p.search = "best-first";
  p.optimal = false;
  return p;
}

TEST(PlanConversion, RoundTripThroughCdrKeepsEverything) {
  const reasoning::RemovalPlan plan = examplePlan();
  const auto msg =
      throughCdr<cairn_msgs::msg::RemovalPlanPubSubType>(toMsg(plan, header(77), 5));
  const PlanMessage back = fromMsg(msg, MessageLimits{});
  EXPECT_EQ(back.header.scene_seq, 77u);
  EXPECT_EQ(back.request_id, 5u);
  EXPECT_EQ(toJson(back.plan), toJson(plan));
}

TEST(PlanConversion, RejectsMalformedSamples) {
  const auto good = toMsg(examplePlan(), header(1), 1);
  auto reject = [&](auto mutate, const std::string& needle) {
    auto m = good;
    mutate(m);
    expectInputError([&] { fromMsg(m, MessageLimits{}); }, needle);
  };
  reject([](auto& m) { m.steps()[0].remove(9); }, "unknown object id 9");
  reject([](auto& m) { m.steps()[0].risk(std::nan("")); }, "risk");
  reject([](auto& m) { m.steps()[0].brace({2, 3}); }, "hands - 1");
  reject([](auto& m) { m.steps()[0].brace({4}); }, "braces the removed object");
  reject([](auto& m) { m.steps()[0].at_risk_probability({}); }, "differ in length");
  reject([](auto& m) { m.task(9); }, "unknown code 9");
  reject([](auto& m) { m.target_id(8); }, "unknown object id 8");
  reject([](auto& m) { m.hands(0); }, "hands");
}

TEST(TaskRequestConversion, RoundTripAndValidation) {
  TaskRequest r;
  r.header = header(0);
  r.request_id = 12;
  r.task = reasoning::RemovalTask::retrieve(4);
  const TaskRequest back = fromMsg(toMsg(r), MessageLimits{});
  EXPECT_EQ(back.request_id, 12u);
  EXPECT_EQ(back.task.kind, reasoning::RemovalTask::Kind::kRetrieve);
  EXPECT_EQ(back.task.target, 4);
  r.task = reasoning::RemovalTask::clear();
  EXPECT_EQ(fromMsg(toMsg(r), MessageLimits{}).task.kind, reasoning::RemovalTask::Kind::kClear);
  auto m = toMsg(r);
  m.task(1);
  m.target_id(1);
  expectInputError([&] { fromMsg(m, MessageLimits{}); }, "not an object id");
}

}  // namespace
}  // namespace cairn::dds
