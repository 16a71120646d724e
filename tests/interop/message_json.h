#pragma once
// The JSON of Fast DDS's generated messages, field for field as tests/interop/peer_json.h writes
// the Cyclone peer's decoded samples (IDL field names; poses as [x y z qx qy qz qw]), so the two
// vendors' readings of one sample compare with ==.

#include <nlohmann/json.hpp>

#include "cairn_msgs/msg/GraspSchedule.h"
#include "cairn_msgs/msg/RemovalPlan.h"
#include "cairn_msgs/msg/SupportGraph.h"

namespace cairn::interop {

nlohmann::json toJson(const cairn_msgs::msg::SupportGraph& g);
nlohmann::json toJson(const cairn_msgs::msg::RemovalPlan& p);
nlohmann::json toJson(const cairn_msgs::msg::GraspSchedule& s);

}  // namespace cairn::interop
