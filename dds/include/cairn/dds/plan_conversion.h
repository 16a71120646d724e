#pragma once
/// @file
/// RemovalPlan <-> cairn_msgs/RemovalPlan and the task request <-> cairn_msgs/TaskRequest.

#include <cstdint>

#include "cairn/dds/message_header.h"
#include "cairn/dds/message_limits.h"
#include "cairn/reasoning/removal_plan.h"
#include "cairn_msgs/msg/RemovalPlan.h"
#include "cairn_msgs/msg/TaskRequest.h"

namespace cairn::dds {

/// A task request: what to plan, for which scene. `header.scene_seq` 0 asks for the latest graph
/// and every later one (a standing request); otherwise only the graph of that scene is planned.
struct TaskRequest {
  MessageHeader header;
  std::uint32_t request_id = 0;  ///< chosen by the requester; echoed in the plan
  reasoning::RemovalTask task;
};

/// A received plan with its header and the request it answers.
struct PlanMessage {
  MessageHeader header;
  std::uint32_t request_id = 0;
  reasoning::RemovalPlan plan;
};

/// The message of `plan` for the scene of `header` answering request `request_id`.
/// @throws InputError as toMsg(MessageHeader).
cairn_msgs::msg::RemovalPlan toMsg(const reasoning::RemovalPlan& plan, const MessageHeader& header,
                                   std::uint32_t request_id);

/// The plan of a received message.
/// @throws InputError naming the field when the sample is unusable: an unknown task code, a
///         retrieval without target (< 2) or with a target not among `objects`, more than
///         limits.max_steps steps / max_braces braces / max_objects objects, a step removing,
///         bracing or releasing an id not among `objects` (unknown id), a step bracing the object
///         it removes or more than hands - 1 objects, a risk / probability / epsilon not finite
///         or outside [0, 1], parallel lists of different lengths, hands < 1, samples < 0, or a
///         string longer than limits.max_string.
PlanMessage fromMsg(const cairn_msgs::msg::RemovalPlan& msg, const MessageLimits& limits);

/// The message of `request`. @throws InputError as toMsg(MessageHeader).
cairn_msgs::msg::TaskRequest toMsg(const TaskRequest& request);

/// The request of a received message.
/// @throws InputError for an unknown task code, a retrieval target < 2, or a bad header.
TaskRequest fromMsg(const cairn_msgs::msg::TaskRequest& msg, const MessageLimits& limits);

}  // namespace cairn::dds
