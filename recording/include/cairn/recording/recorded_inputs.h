#pragma once
/// @file
/// What `cairn check-plan --log FILE` checks: the latest grasp schedule of a recording and the
/// support graph (and removal plan, if recorded) of the same scene sequence, decoded from the
/// recorded CDR bytes with the generated types and converted with the DDS edge's conversions.

#include <cstdint>
#include <optional>

#include "cairn/dds/message_limits.h"
#include "cairn/planner/grasp_schedule.h"
#include "cairn/planner/planning_scene.h"
#include "cairn/reasoning/removal_plan.h"
#include "cairn/reasoning/support_graph.h"
#include "cairn/recording/recording_file.h"

namespace cairn::recording {

/// The DDS type names cairn records (fastddsgen -typeros2 names).
inline constexpr const char* kGraphType = "cairn_msgs::msg::dds_::SupportGraph_";
inline constexpr const char* kPlanType = "cairn_msgs::msg::dds_::RemovalPlan_";
inline constexpr const char* kScheduleType = "cairn_msgs::msg::dds_::GraspSchedule_";
inline constexpr const char* kRequestType = "cairn_msgs::msg::dds_::TaskRequest_";
inline constexpr const char* kCloudType = "sensor_msgs::msg::dds_::PointCloud2_";

/// The inputs of a check found in a recording.
struct RecordedCheckInputs {
  std::uint64_t scene_seq = 0;
  reasoning::SupportGraph graph;    ///< with its probabilistic scene
  planner::GraspSchedule schedule;  ///< see schedule_conversion.h for the restored fields
  std::optional<reasoning::RemovalPlan> plan;  ///< of the same scene sequence, when recorded
  std::int64_t schedule_receive_time_ns = 0;
  int graphs = 0, plans = 0, schedules = 0;  ///< samples of each kind in the recording
};

/// The latest schedule (of `scene_seq` when given) and the latest graph and plan of its scene
/// sequence. The schedule's scene is the graph's planning scene with `inflation`.
/// @throws InputError when the recording has no schedule (of that sequence) or no graph of its
///         sequence, or a sample cannot be decoded or is rejected by its conversion.
RecordedCheckInputs checkInputsFromRecording(const Recording& recording,
                                             std::optional<std::uint64_t> scene_seq = {},
                                             const dds::MessageLimits& limits = {},
                                             const planner::UncertaintyInflation& inflation = {});

}  // namespace cairn::recording
