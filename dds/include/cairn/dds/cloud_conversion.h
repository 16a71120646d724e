#pragma once
/// @file
/// PointCloud <-> sensor_msgs/PointCloud2 (the input cloud, in ROS 2's layout and type name).
///
/// Written clouds have the fields `x y z` (FLOAT32, offsets 0 4 8), then `rgb` (FLOAT32 holding
/// the packed 0x00RRGGBB bits, as PCL and ROS 2 drivers write it) when the cloud has colours and
/// `label` (UINT32) when it has labels; little-endian, row_step = width * point_step, is_dense
/// when every point is finite. Organized clouds keep width x height.
///
/// Read clouds may have any field layout: `x y z` are required (FLOAT32 or FLOAT64, count 1);
/// `rgb` / `rgba` (FLOAT32 bits or UINT32/INT32) and `label` (any integer type, non-negative)
/// are optional; other fields are ignored. Big-endian data is accepted.

#include "cairn/core/point_cloud.h"
#include "cairn/dds/message_header.h"
#include "cairn/dds/message_limits.h"
#include "sensor_msgs/msg/PointCloud2.h"

namespace cairn::dds {

/// The ROS 2 message of `cloud` with the std_msgs/Header from `header` (stamp, frame).
/// @throws InputError when the cloud is inconsistent (points != width x height, colours or
///         labels neither empty nor of the points' length) or too large for 32-bit sizes.
sensor_msgs::msg::PointCloud2 toMsg(const PointCloud& cloud, const MessageHeader& header);

/// The cloud of a received message; `header`, when given, receives its stamp and frame.
/// @throws InputError naming the problem when the sample is unusable: no points, more than
///         limits.max_points points or limits.max_cloud_bytes bytes, data size not row_step x
///         height, row_step < width x point_step, a field outside point_step or duplicated, x/y/z
///         missing or of another type, an unsupported rgb/label type, a negative label, or no
///         finite point. Non-finite points are kept (organized clouds mark missing data so).
PointCloud fromMsg(const sensor_msgs::msg::PointCloud2& msg, const MessageLimits& limits,
                   MessageHeader* header = nullptr);

}  // namespace cairn::dds
