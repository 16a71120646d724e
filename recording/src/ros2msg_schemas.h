#pragma once
// The "ros2msg" schemas of MCAP recordings (mcap_file.h): for a DDS type name of cairn's IDL
// ("cairn_msgs::msg::dds_::SupportGraph_") the ROS 2 type name ("cairn_msgs/msg/SupportGraph")
// and the schema text rosbag2 writes: the type's .msg definition, then for every message type
// it uses (depth first, each once) a line of 80 '=', "MSG: pkg/Name" and that type's .msg. The
// .msg files are idl/cairn_msgs/msg/ and recording/ros2msg/ (the ROS 2 types cairn's IDL
// mirrors), compiled in. Private to recording/src.

#include <string>

namespace cairn::recording::detail {

/// "pkg/msg/Name" for "pkg::msg::dds_::Name_"; empty when `dds_type_name` is not of that form.
std::string ros2TypeName(const std::string& dds_type_name);

/// "pkg::msg::dds_::Name_" for "pkg/msg/Name" (or "pkg/Name"); empty when not of that form.
std::string ddsTypeName(const std::string& ros2_type_name);

/// The schema text of a ROS 2 type ("pkg/msg/Name"); empty when its .msg (or that of a type it
/// uses) is not compiled in.
std::string ros2msgSchema(const std::string& ros2_type_name);

}  // namespace cairn::recording::detail
