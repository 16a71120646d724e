// The standing-scene posterior (prob-rest) on the wire: the reach Gaussians and the kept draws
// with their redraws travel (SupportGraph.idl, TypeGaussian.idl), through the generated type
// and the wire type alike, so a receiver regenerates every sample; bad standing fields are
// rejected with the field's name.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <functional>
#include <string>
#include <vector>

#include "cairn/core/error.h"
#include "cairn/dds/graph_conversion.h"
#include "cairn/dds/graph_wire.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/reasoning/support_graph_io.h"
#include "cairn_msgs/msg/SupportGraphPubSubTypes.h"
#include "example_header.h"

namespace cairn::dds {
namespace {

using Bytes = std::vector<unsigned char>;
using testing::header;

perception::TypeGaussian boxGaussian(const Eigen::VectorXd& mean, double variance) {
  perception::TypeGaussian g;
  g.type = PrimitiveType::kBox;
  g.mean = mean;
  g.covariance = Eigen::MatrixXd::Identity(10, 10) * variance;
  g.hypotheses = 12;
  g.effective_samples = 6.5;
  return g;
}

// A table z = 0 (gravity -z) with box 2 whose hidden bottom ends 2 cm above the table unless it
// reaches it (its reach Gaussian), and box 3 on top of it: box 2 stands only in the draws
// that take its reach alternative, so prob-rest redraws it.
perception::ProbabilisticScene standingScene() {
  perception::ProbabilisticScene s;
  s.source = "test";
  s.table.normal = Eigen::Vector3d::UnitZ();
  s.table.offset = 0.0;
  s.table.hull = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  s.gravity = Eigen::Vector3d(0, 0, -9.81);
  Eigen::VectorXd lower(10), reach(10), upper(10);
  lower << 0, 0, 0.06, 1, 0, 0, 0, 0.1, 0.1, 0.08;  // bottom at 0.02
  reach << 0, 0, 0.05, 1, 0, 0, 0, 0.1, 0.1, 0.1;   // bottom at 0
  upper << 0, 0, 0.15, 1, 0, 0, 0, 0.08, 0.08, 0.1;
  perception::ObjectDistribution a;
  a.id = 2;
  a.point_count = 900;
  a.fit = true;
  a.distribution = perception::PrimitiveDistribution(
      {1.0, 0.0, 0.0}, {boxGaussian(lower, 1e-6), std::nullopt, std::nullopt},
      {boxGaussian(reach, 1e-6), std::nullopt, std::nullopt});
  perception::ObjectDistribution b;
  b.id = 3;
  b.point_count = 700;
  b.fit = true;
  b.distribution = perception::PrimitiveDistribution(
      {1.0, 0.0, 0.0}, {boxGaussian(upper, 1e-6), std::nullopt, std::nullopt});
  s.objects = {a, b};
  return s;
}

reasoning::SupportGraph standingGraph() {
  reasoning::SupportGraphOptions o;
  o.samples = 40;
  o.threads = 1;
  o.seed = 7;
  o.standing = true;
  return reasoning::estimateSupportGraph(standingScene(), o);
}

Bytes generatedBytes(const cairn_msgs::msg::SupportGraph& msg) {
  cairn_msgs::msg::SupportGraphPubSubType type;
  auto* data = const_cast<cairn_msgs::msg::SupportGraph*>(&msg);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  EXPECT_TRUE(type.serialize(data, &payload));
  return Bytes(payload.data, payload.data + payload.length);
}

// The received graph regenerates the sender's samples exactly.
void expectSameSamples(const reasoning::SupportGraph& sent,
                       const reasoning::SupportGraph& received) {
  ASSERT_EQ(received.samples, sent.samples);
  for (int i = 0; i < sent.samples; ++i) {
    const Scene a = sent.sampleScene(i), b = received.sampleScene(i);
    ASSERT_EQ(a.objects.size(), b.objects.size());
    for (std::size_t k = 0; k < a.objects.size(); ++k) {
      EXPECT_EQ(a.objects[k].primitive.state(), b.objects[k].primitive.state())
          << "sample " << i << " object " << a.objects[k].id;
    }
  }
}

TEST(StandingGraphConversion, ReachGaussiansDrawsAndRedrawsTravel) {
  const reasoning::SupportGraph graph = standingGraph();
  // The case the fields are for: conditioned, with redrawn samples and a reach Gaussian.
  ASSERT_TRUE(graph.standing);
  ASSERT_TRUE(graph.conditioned);
  ASSERT_FALSE(graph.sample_redraws.empty());
  ASSERT_GT(graph.drawn, 0);
  ASSERT_TRUE(graph.scene.objects[0].distribution.hasReach());
  const MessageHeader h = header(11);
  const cairn_msgs::msg::SupportGraph msg = toMsg(graph, h);
  EXPECT_TRUE(msg.standing());
  EXPECT_EQ(msg.sample_draws().size(), static_cast<std::size_t>(graph.samples));
  EXPECT_EQ(msg.sample_redraw_offsets().size(), static_cast<std::size_t>(graph.samples) + 1);
  EXPECT_EQ(msg.objects()[0].gaussians()[0].reach_mean().size(), 10u);
  EXPECT_EQ(msg.objects()[0].gaussians()[0].reach_covariance().size(), 55u);
  EXPECT_TRUE(msg.objects()[1].gaussians()[0].reach_mean().empty());
  // The generated type and the wire type write the same bytes and read the same graph.
  Bytes wire(graphWireSize(graph, h));
  ASSERT_EQ(writeGraphWire(graph, h, wire.data(), wire.size()), wire.size());
  EXPECT_EQ(wire, generatedBytes(msg));
  GraphMessage from_wire;
  readGraphWire(wire.data(), wire.size(), MessageLimits{}, &from_wire);
  const GraphMessage from_msg = fromMsg(msg, MessageLimits{});
  reasoning::SupportGraph expected = graph;
  expected.scene.source = h.source;
  for (const GraphMessage* back : {static_cast<const GraphMessage*>(&from_wire), &from_msg}) {
    EXPECT_EQ(toJson(back->graph, true), toJson(expected, true));
    EXPECT_EQ(back->graph.stood_as_drawn, graph.stood_as_drawn);
    EXPECT_EQ(back->graph.repair_analyses, graph.repair_analyses);
    EXPECT_TRUE(back->graph.scene.objects[0].distribution.hasReach());
    expectSameSamples(graph, back->graph);
  }
}

TEST(StandingGraphConversion, ThePapersPosteriorHasNoStandingFields) {
  reasoning::SupportGraphOptions o;
  o.samples = 10;
  o.threads = 1;
  o.standing = false;
  const reasoning::SupportGraph graph = reasoning::estimateSupportGraph(standingScene(), o);
  const cairn_msgs::msg::SupportGraph msg = toMsg(graph, header(3));
  EXPECT_FALSE(msg.standing());
  EXPECT_TRUE(msg.sample_draws().empty() && msg.sample_redraw_offsets().empty());
  const GraphMessage back = fromMsg(msg, MessageLimits{});
  EXPECT_FALSE(back.graph.standing);
  expectSameSamples(graph, back.graph);
}

TEST(StandingGraphConversion, RejectsBadStandingFieldsNamingThem) {
  const cairn_msgs::msg::SupportGraph good = toMsg(standingGraph(), header(1));
  ASSERT_GE(good.sample_redraw_objects().size(), 1u);
  using Msg = cairn_msgs::msg::SupportGraph;
  const std::vector<std::pair<std::function<void(Msg&)>, std::string>> cases = {
      {[](Msg& m) { m.standing(false); }, "standing"},
      {[](Msg& m) { m.drawn(m.samples() - 1); }, "drawn"},
      {[](Msg& m) { m.stood(m.drawn() + 1); }, "stood"},
      {[](Msg& m) { m.stood_as_drawn(m.stood() + 1); }, "stood"},
      {[](Msg& m) { m.sample_draws().pop_back(); }, "sample_draws"},
      {[](Msg& m) { std::swap(m.sample_draws()[0], m.sample_draws()[1]); }, "sample_draws"},
      {[](Msg& m) { m.sample_draws().back() = m.drawn(); }, "sample_draws"},
      {[](Msg& m) { m.sample_redraw_offsets().pop_back(); }, "sample_redraw_offsets"},
      {[](Msg& m) { m.sample_redraw_attempts().pop_back(); }, "sample_redraw_attempts"},
      {[](Msg& m) { m.sample_redraw_objects()[0] = 9; }, "sample_redraw_objects"},
      {[](Msg& m) { m.sample_redraw_attempts()[0] = 0; }, "sample_redraw_attempts"},
      {[](Msg& m) { m.conditioned(false); }, "not conditioned"},
      {[](Msg& m) { m.objects()[0].gaussians()[0].reach_mean().pop_back(); }, "reach"},
      {[](Msg& m) { m.objects()[0].gaussians()[0].reach_covariance()[0] = -1.0; }, "reach"},
  };
  for (const auto& [mutate, needle] : cases) {
    Msg m = good;
    mutate(m);
    std::string generated, wire;
    try {
      fromMsg(m, MessageLimits{});
    } catch (const InputError& e) {
      generated = e.what();
    }
    EXPECT_NE(generated.find(needle), std::string::npos) << "'" << generated << "'";
    // The wire type rejects it with the same message.
    const Bytes bytes = generatedBytes(m);
    GraphMessage out;
    try {
      readGraphWire(bytes.data(), bytes.size(), MessageLimits{}, &out);
    } catch (const InputError& e) {
      wire = e.what();
    }
    EXPECT_EQ(wire, generated);
  }
}

}  // namespace
}  // namespace cairn::dds
