// The perception component's validation of a received sensor_msgs/PointCloud2 (fromMsg).
#include "cairn/dds/cloud_conversion.h"
#include "dds_sample.h"
#include "fuzz_input.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto msg = cairn::fuzz::decodeSample<sensor_msgs::msg::PointCloud2PubSubType>(data, size);
  if (!msg) return 0;
  cairn::dds::MessageLimits limits;
  limits.max_cloud_bytes = 64u << 20;  // inside -malloc_limit_mb
  cairn::fuzz::expectValueOrInputError([&] { cairn::dds::fromMsg(*msg, limits); });
  return 0;
}
