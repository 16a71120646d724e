#pragma once
// Test helpers of the recording tests: the plan checker's stack and brace scenes with their
// support graphs, removal plans and grasp schedules, as the DDS messages a live system publishes
// (serialized with the generated types, exactly as they travel), and as recorded samples.

#include <fastdds/rtps/common/SerializedPayload.h>

#include <string>
#include <vector>

#include "cairn/dds/dds_settings.h"
#include "cairn/dds/graph_conversion.h"
#include "cairn/dds/message_header.h"
#include "cairn/dds/plan_conversion.h"
#include "cairn/dds/schedule_conversion.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/recording/recorded_inputs.h"
#include "cairn/recording/recording_file.h"
#include "cairn_msgs/msg/GraspSchedulePubSubTypes.h"
#include "cairn_msgs/msg/RemovalPlanPubSubTypes.h"
#include "cairn_msgs/msg/SupportGraphPubSubTypes.h"
#include "checker/checker_scenes.h"

namespace cairn::recording::testing {

/// The serialized form of `msg` (encapsulation + CDR) as a DDS writer sends it.
template <class PubSubType>
std::vector<std::uint8_t> serialize(const typename PubSubType::type& msg) {
  PubSubType type;
  auto* data = const_cast<typename PubSubType::type*>(&msg);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) throw std::runtime_error("serialize failed");
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

/// One scene as the live system publishes it: its support graph (with per-sample edges), a
/// removal plan and the grasp planner's schedule, all of scene sequence `seq`.
struct LiveScene {
  perception::ProbabilisticScene scene;
  reasoning::SupportGraph graph;
  reasoning::RemovalPlan plan;
  planner::GraspSchedule schedule;
  dds::MessageHeader header;
};

inline reasoning::SupportGraph graphOf(const perception::ProbabilisticScene& scene) {
  reasoning::SupportGraphOptions o;
  o.samples = 20;
  o.seed = 3;
  o.threads = 1;
  o.standing = false;  // the paper's posterior, as the perception component publishes
  return reasoning::estimateSupportGraph(scene, o);
}

inline dds::MessageHeader headerOf(const std::string& source, std::uint64_t seq) {
  dds::MessageHeader h;
  h.stamp_ns = 1765950000000000000LL + static_cast<std::int64_t>(seq);
  h.scene_seq = seq;
  h.source = source;
  return h;
}

/// The stack scene: top (3), bottom (2), can (4).
inline LiveScene stackLive(std::uint64_t seq = 1) {
  LiveScene l;
  l.scene = checker::testing::stackScene();
  l.graph = graphOf(l.scene);
  l.plan =
      checker::testing::plan(l.scene, reasoning::RemovalTask::clear(),
                             {checker::testing::removalStep(3), checker::testing::removalStep(2),
                              checker::testing::removalStep(4)});
  l.schedule = checker::testing::schedule(l.scene, l.plan);
  l.header = headerOf(l.scene.source, seq);
  return l;
}

/// The Fig. 5 brace scene: retrieve the can, brace the board (held at the end).
inline LiveScene braceLive(std::uint64_t seq = 1) {
  const checker::testing::BraceScene f = checker::testing::braceScene();
  LiveScene l;
  l.scene = f.scene;
  l.graph = graphOf(l.scene);
  l.plan = checker::testing::plan(l.scene, reasoning::RemovalTask::retrieve(f.can),
                                  {checker::testing::removalStep(f.can, {f.board})}, {f.board});
  l.schedule = checker::testing::schedule(l.scene, l.plan);
  l.header = headerOf(l.scene.source, seq);
  return l;
}

inline RecordedSample sample(const std::string& relative_topic, const std::string& type,
                             std::vector<std::uint8_t> payload, std::int64_t t_ns) {
  RecordedSample s;
  s.topic = dds::DdsSettings{}.topic(relative_topic);
  s.type_name = type;
  s.receive_time_ns = t_ns;
  s.source_time_ns = t_ns - 1000;
  for (std::size_t i = 0; i < s.writer.size(); ++i) s.writer[i] = static_cast<std::uint8_t>(i + 1);
  s.payload = std::move(payload);
  return s;
}

/// The samples a recorder would write for `live` (graph, plan, then `schedule`, which defaults
/// to the live one).
inline std::vector<RecordedSample> samplesOf(const LiveScene& live,
                                             const planner::GraspSchedule* schedule = nullptr) {
  const std::int64_t t = live.header.stamp_ns;
  return {
      sample(dds::kGraphTopic, kGraphType,
             serialize<cairn_msgs::msg::SupportGraphPubSubType>(dds::toMsg(live.graph, live.header)),
             t + 1000000),
      sample(dds::kPlanTopic, kPlanType,
             serialize<cairn_msgs::msg::RemovalPlanPubSubType>(dds::toMsg(live.plan, live.header, 7)),
             t + 2000000),
      sample(dds::kScheduleTopic, kScheduleType,
             serialize<cairn_msgs::msg::GraspSchedulePubSubType>(
                 dds::toMsg(schedule ? *schedule : live.schedule, live.header, 7)),
             t + 3000000),
  };
}

/// Writes a recording of `samples` to `path`.
inline void writeRecording(const std::string& path, const std::vector<RecordedSample>& samples) {
  RecordingHeader h;
  h.created = "2026-12-17T00:00:00Z";
  h.topics = {"rt/cairn/support_graph", "rt/cairn/removal_plan", "rt/cairn/grasp_schedule"};
  RecordingWriter w(path, h);
  for (const RecordedSample& s : samples) w.write(s);
  w.close();
}

}  // namespace cairn::recording::testing
