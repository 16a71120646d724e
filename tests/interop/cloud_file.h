#pragma once
// The cloud file cyclone_peer publishes (--cloud): a sensor_msgs/PointCloud2 as cairn's toMsg
// makes it, little-endian: "CAIRNPC2", u32 height, width, point_step, row_step, u8 is_bigendian,
// u8 is_dense, u32 field count, per field (u32 name length, name, u32 offset, u8 datatype,
// u32 count), u32 frame length, frame, u64 data size, data.

#include <string>

#include "cairn/perception/point_cloud_scene.h"

namespace cairn::interop {

/// Writes `cloud` (frame "camera") to `path`. @throws InputError when it cannot be written.
void writeCloudFile(const PointCloud& cloud, const std::string& path);

}  // namespace cairn::interop
