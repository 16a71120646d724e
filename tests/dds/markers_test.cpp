// Live markers: the MarkerArray of a support graph and of a removal plan (ids, types, poses and
// sizes against the graph; the table frame), the "markers" config switch, and on DDS: perception
// and reasoning on one participant publish them, and a subscriber (its own participant) receives
// them matching the graph it received on the graph topic.
#include <gtest/gtest.h>

#include <map>
#include <mutex>
#include <optional>

#include "cairn/core/error.h"
#include "cairn/components/component_config.h"
#include "cairn/dds/graph_conversion.h"
#include "cairn/dds/marker_conversion.h"
#include "cairn/dds/participant.h"
#include "cairn/components/perception_component.h"
#include "cairn/components/reasoning_component.h"
#include "cairn/reasoning/removal_planner.h"
#include "cairn_msgs/msg/SupportGraphPubSubTypes.h"
#include "process_harness.h"
#include "reasoning/removal_scenes.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

namespace cairn::dds {
namespace {

using namespace std::chrono_literals;
using visualization_msgs::msg::Marker;
using visualization_msgs::msg::MarkerArray;
namespace K = visualization_msgs::msg::Marker_Constants;

Eigen::Vector3d position(const Marker& m) {
  return {m.pose().position().x(), m.pose().position().y(), m.pose().position().z()};
}
Eigen::Vector3d scale(const Marker& m) { return {m.scale().x(), m.scale().y(), m.scale().z()}; }
Eigen::Quaterniond orientation(const Marker& m) {
  const auto& q = m.pose().orientation();
  return {q.w(), q.x(), q.y(), q.z()};
}
std::vector<const Marker*> inNamespace(const MarkerArray& a, const std::string& ns) {
  std::vector<const Marker*> out;
  for (const Marker& m : a.markers()) {
    if (m.ns() == ns) out.push_back(&m);
  }
  return out;
}

// Checks the scene markers against the graph: X maps frame C into the markers' frame.
void expectSceneMarkersMatch(const MarkerArray& a, const reasoning::SupportGraph& g,
                             const Eigen::Isometry3d& X = Eigen::Isometry3d::Identity()) {
  ASSERT_FALSE(a.markers().empty());
  EXPECT_EQ(a.markers()[0].action(), K::DELETEALL);
  const auto prims = inNamespace(a, "cairn/primitives");
  ASSERT_EQ(prims.size(), g.objects.size());
  std::map<int, Eigen::Vector3d> centre;
  for (std::size_t k = 0; k < prims.size(); ++k) {
    const Marker& m = *prims[k];
    EXPECT_EQ(m.id(), g.objects[k]);
    EXPECT_EQ(m.action(), K::ADD);
    const perception::ObjectDistribution* o = nullptr;
    for (const auto& d : g.scene.objects) {
      if (d.id == m.id()) o = &d;
    }
    ASSERT_NE(o, nullptr);
    const Primitive p = o->distribution.mostLikely().transformed(X);
    centre[m.id()] = p.center();
    EXPECT_LT((position(m) - p.center()).norm(), 1e-9) << m.id();
    if (const Box* b = p.box()) {
      EXPECT_EQ(m.type(), K::CUBE);
      EXPECT_LT((scale(m) - b->size).norm(), 1e-9);
      EXPECT_LT(orientation(m).angularDistance(b->R_CB), 1e-6);
    } else if (const Cylinder* c = p.cylinder()) {
      EXPECT_EQ(m.type(), K::CYLINDER);
      EXPECT_LT((scale(m) - Eigen::Vector3d(2 * c->radius, 2 * c->radius, c->height)).norm(), 1e-9);
      EXPECT_LT((orientation(m) * Eigen::Vector3d::UnitZ()).cross(c->axis).norm(), 1e-6);
    } else {
      EXPECT_EQ(m.type(), K::SPHERE);
      EXPECT_NEAR(m.scale().x(), 2 * p.sphere()->radius, 1e-9);
    }
  }
  const auto arrows = inNamespace(a, "cairn/support");
  const auto labels = inNamespace(a, "cairn/support_p");
  ASSERT_EQ(arrows.size(), g.edges.size());
  ASSERT_EQ(labels.size(), g.edges.size());
  for (std::size_t e = 0; e < g.edges.size(); ++e) {
    const Marker& m = *arrows[e];
    EXPECT_EQ(m.type(), K::ARROW);
    EXPECT_EQ(m.id(), static_cast<int>(e));
    ASSERT_EQ(m.points().size(), 2u);
    const Eigen::Vector3d to(m.points()[1].x(), m.points()[1].y(), m.points()[1].z());
    EXPECT_LT((to - centre.at(g.edges[e].supported)).norm(), 1e-9);
    EXPECT_NEAR(m.scale().x(), 0.004 + 0.01 * g.edges[e].probability, 1e-9);
    char text[16];
    std::snprintf(text, sizeof text, "P=%.2f", g.edges[e].probability);
    EXPECT_EQ(labels[e]->text(), text);
    EXPECT_EQ(labels[e]->type(), K::TEXT_VIEW_FACING);
  }
}

reasoning::SupportGraph fig5Graph() {
  reasoning::SupportGraphOptions options;
  options.samples = 30;
  options.seed = 3;
  return reasoning::estimateSupportGraph(
      cairn::testing::nearlyCertain(cairn::testing::fig5().scene, 1e-4), options);
}

TEST(MarkerConversionTest, SceneMarkersAreTheGraphsPrimitivesAndEdges) {
  const reasoning::SupportGraph g = fig5Graph();
  ASSERT_EQ(g.objects.size(), 3u);
  ASSERT_FALSE(g.edges.empty());
  MessageHeader header;
  header.frame_id = "camera";
  const MarkerArray a = sceneMarkers(g, header);
  EXPECT_EQ(a.markers()[0].header().frame_id(), "camera");
  expectSceneMarkersMatch(a, g);

  // The table frame: the table plane is z = 0, its normal +z.
  MarkerOptions table;
  table.frame = MarkerFrame::kTable;
  const MarkerArray t = sceneMarkers(g, header, table);
  EXPECT_EQ(t.markers()[0].header().frame_id(), "cairn_table");
  const Eigen::Isometry3d X_TC = tableFrameOf(g.scene.table);
  expectSceneMarkersMatch(t, g, X_TC);
  const Eigen::Vector3d on_table = g.scene.table.project(Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_NEAR((X_TC * on_table).z(), 0.0, 1e-9);
  EXPECT_LT((X_TC.linear() * g.scene.table.normal - Eigen::Vector3d::UnitZ()).norm(), 1e-9);
  table.table_frame_id.clear();
  EXPECT_THROW(sceneMarkers(g, header, table), InputError);
}

TEST(MarkerConversionTest, PlanMarkersMarkTheOrderTheRemovalAndTheBraces) {
  const cairn::testing::Fig5 f = cairn::testing::fig5();
  const reasoning::SupportGraph g = fig5Graph();
  const reasoning::RemovalPlan plan = reasoning::planRemoval(
      g, reasoning::RemovalTask::retrieve(f.can), reasoning::RemovalPlannerOptions{});
  ASSERT_EQ(plan.steps.size(), 1u);
  ASSERT_EQ(plan.steps[0].brace, std::vector<int>{f.board});
  const MarkerArray a = planMarkers(plan, g, MessageHeader{});
  EXPECT_EQ(a.markers()[0].action(), K::DELETEALL);
  const auto order = inNamespace(a, "cairn/plan_order");
  ASSERT_EQ(order.size(), 1u);
  EXPECT_EQ(order[0]->id(), f.can);
  EXPECT_EQ(order[0]->text(), "1 remove");
  const auto removed = inNamespace(a, "cairn/plan_remove");
  ASSERT_EQ(removed.size(), 1u);
  EXPECT_EQ(removed[0]->id(), f.can);
  const auto braced = inNamespace(a, "cairn/plan_brace");
  ASSERT_EQ(braced.size(), 1u);
  EXPECT_EQ(braced[0]->id(), f.board);
  EXPECT_EQ(braced[0]->type(), K::CUBE);
}

TEST(MarkerConversionTest, OneConfigSwitchTurnsMarkersOff) {
  const components::ComponentConfig on =
      components::componentConfigFromJson(nlohmann::json::object());
  EXPECT_TRUE(on.perception.markers.enabled);
  EXPECT_TRUE(on.reasoning.markers.enabled);
  const components::ComponentConfig off =
      components::componentConfigFromJson({{"markers", {{"enabled", false}}}});
  EXPECT_FALSE(off.perception.markers.enabled);
  EXPECT_FALSE(off.reasoning.markers.enabled);
  const components::ComponentConfig table =
      components::componentConfigFromJson({{"markers", {{"frame", "table"}}}});
  EXPECT_EQ(table.reasoning.markers.frame, MarkerFrame::kTable);
  EXPECT_THROW(components::componentConfigFromJson({{"markers", {{"frame", "world"}}}}),
               InputError);
  EXPECT_THROW(components::componentConfigFromJson({{"markers", {{"enabled", "no"}}}}), InputError);
}

TEST(MarkersOnDdsTest, ASubscriberReceivesMarkersMatchingTheGraph) {
  const std::string dir = testing::tempDir("markers");
  const DdsSettings settings = testing::loopbackSettings(123);
  Participant participant(settings, "test-markers");
  // The observer has a participant of its own: the components' registers the graph's wire type
  // under the generated type's name.
  Participant observer(settings, "test-markers-observer");
  const components::Logger log("test");
  components::ReasoningComponentOptions reasoning_options;
  reasoning_options.dds = settings;
  components::PerceptionComponentOptions perception_options;
  perception_options.dds = settings;
  perception_options.input.path = testing::writeTestScene(dir);
  perception_options.fitter.iterations = 100;
  perception_options.support.samples = 40;

  std::mutex mutex;
  std::optional<reasoning::SupportGraph> graph;
  std::optional<MarkerArray> scene, plan;
  Reader<cairn_msgs::msg::SupportGraphPubSubType> graphs(
      observer, settings.topic(kGraphTopic), kResultReaderProfile,
      [&](cairn_msgs::msg::SupportGraph&& msg, const SampleMeta&) {
        reasoning::SupportGraph g = fromMsg(msg, settings.limits).graph;
        std::lock_guard<std::mutex> lock(mutex);
        graph = std::move(g);
      });
  Reader<visualization_msgs::msg::MarkerArrayPubSubType> scene_markers(
      observer, settings.topic(kSceneMarkersTopic), kRequestReaderProfile,
      [&](MarkerArray&& msg, const SampleMeta&) {
        std::lock_guard<std::mutex> lock(mutex);
        scene = std::move(msg);
      });
  Reader<visualization_msgs::msg::MarkerArrayPubSubType> plan_markers(
      observer, settings.topic(kPlanMarkersTopic), kRequestReaderProfile,
      [&](MarkerArray&& msg, const SampleMeta&) {
        std::lock_guard<std::mutex> lock(mutex);
        plan = std::move(msg);
      });
  components::ReasoningComponent reasoning(reasoning_options, log, participant);
  components::PerceptionComponent perception(perception_options, log, participant);
  reasoning.start();
  perception.start();
  ASSERT_TRUE(testing::waitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return graph && scene && plan;
      },
      180s))
      << "no graph, scene markers and plan markers";
  perception.stop();
  reasoning.stop();
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(scene->markers()[0].header().frame_id(), kCameraFrame);
  expectSceneMarkersMatch(*scene, *graph);
  EXPECT_FALSE(inNamespace(*plan, "cairn/plan_order").empty());
  EXPECT_EQ(inNamespace(*plan, "cairn/plan_remove").size(), 1u);
}

}  // namespace
}  // namespace cairn::dds
