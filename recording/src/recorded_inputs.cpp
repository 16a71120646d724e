#include "cairn/recording/recorded_inputs.h"

#include <fastdds/rtps/common/SerializedPayload.h>

#include "cairn/core/error.h"
#include "cairn/dds/graph_conversion.h"
#include "cairn/dds/plan_conversion.h"
#include "cairn/dds/schedule_conversion.h"
#include "cairn_msgs/msg/GraspSchedulePubSubTypes.h"
#include "cairn_msgs/msg/RemovalPlanPubSubTypes.h"
#include "cairn_msgs/msg/SupportGraphPubSubTypes.h"

namespace cairn::recording {
namespace {

/// Decodes a recorded payload with the generated type.
template <class PubSubType>
typename PubSubType::type decode(const RecordedSample& s, std::size_t index) {
  const std::string where = "recorded sample " + std::to_string(index) + " (" + s.topic + ")";
  throwInputErrorUnless(s.payload.size() >= 4 && s.payload.size() <= kMaxRecordBytes,
                        where + ": payload too short");
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(s.payload.size()));
  std::copy(s.payload.begin(), s.payload.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(s.payload.size());
  typename PubSubType::type msg;
  PubSubType type;
  bool ok = false;
  try {
    ok = type.deserialize(&payload, &msg);
  } catch (...) {
    ok = false;
  }
  throwInputErrorUnless(ok, where + ": the CDR bytes do not decode as " + s.type_name);
  return msg;
}

}  // namespace

RecordedCheckInputs checkInputsFromRecording(const Recording& recording,
                                             std::optional<std::uint64_t> scene_seq,
                                             const dds::MessageLimits& limits,
                                             const planner::UncertaintyInflation& inflation) {
  RecordedCheckInputs out;
  int schedule_index = -1;
  std::uint64_t schedule_seq = 0;
  for (std::size_t i = 0; i < recording.samples.size(); ++i) {
    const RecordedSample& s = recording.samples[i];
    if (s.type_name == kGraphType) ++out.graphs;
    if (s.type_name == kPlanType) ++out.plans;
    if (s.type_name != kScheduleType) continue;
    ++out.schedules;
    const auto msg = decode<cairn_msgs::msg::GraspSchedulePubSubType>(s, i);
    const std::uint64_t seq = msg.header().scene_seq();
    if (scene_seq && seq != *scene_seq) continue;
    schedule_index = static_cast<int>(i);
    schedule_seq = seq;
  }
  throwInputErrorUnless(schedule_index >= 0,
                        scene_seq ? "the recording has no grasp schedule of scene sequence " +
                                        std::to_string(*scene_seq)
                                  : std::string("the recording has no grasp schedule"));
  out.scene_seq = schedule_seq;

  int graph_index = -1, plan_index = -1;
  for (std::size_t i = 0; i < recording.samples.size(); ++i) {
    const RecordedSample& s = recording.samples[i];
    if (s.type_name == kGraphType) {
      const auto msg = decode<cairn_msgs::msg::SupportGraphPubSubType>(s, i);
      if (msg.header().scene_seq() == schedule_seq) graph_index = static_cast<int>(i);
    } else if (s.type_name == kPlanType) {
      const auto msg = decode<cairn_msgs::msg::RemovalPlanPubSubType>(s, i);
      if (msg.header().scene_seq() == schedule_seq) plan_index = static_cast<int>(i);
    }
  }
  throwInputErrorUnless(graph_index >= 0, "the recording has no support graph of scene sequence " +
                                              std::to_string(schedule_seq) +
                                              " (the latest schedule's scene)");
  try {
    out.graph = dds::fromMsg(
                    decode<cairn_msgs::msg::SupportGraphPubSubType>(
                        recording.samples[graph_index], static_cast<std::size_t>(graph_index)),
                    limits)
                    .graph;
    if (plan_index >= 0) {
      out.plan = dds::fromMsg(decode<cairn_msgs::msg::RemovalPlanPubSubType>(
                                  recording.samples[plan_index], static_cast<std::size_t>(plan_index)),
                              limits)
                     .plan;
    }
    dds::ScheduleContext context;
    context.scene = planner::planningSceneFrom(out.graph.scene, inflation);
    context.plan = out.plan;
    const RecordedSample& s = recording.samples[schedule_index];
    out.schedule = dds::fromMsg(decode<cairn_msgs::msg::GraspSchedulePubSubType>(
                               s, static_cast<std::size_t>(schedule_index)),
                           limits, context)
                       .schedule;
    out.schedule_receive_time_ns = s.receive_time_ns;
  } catch (const InputError& e) {
    throw InputError(std::string("recorded scene sequence ") + std::to_string(schedule_seq) +
                     ": " + e.what());
  }
  return out;
}

}  // namespace cairn::recording
