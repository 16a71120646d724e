// The reasoning component's validation of a received task request (fromMsg(TaskRequest)).
#include "cairn/dds/plan_conversion.h"
#include "cairn_msgs/msg/TaskRequestPubSubTypes.h"
#include "dds_sample.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto msg = cairn::fuzz::decodeSample<cairn_msgs::msg::TaskRequestPubSubType>(data, size);
  if (!msg) return 0;
  cairn::fuzz::expectValueOrInputError(
      [&] { cairn::dds::fromMsg(*msg, cairn::dds::MessageLimits{}); });
  return 0;
}
