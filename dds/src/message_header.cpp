#include "cairn/dds/message_header.h"

#include <chrono>
#include <limits>

#include "cairn/core/error.h"
#include "graph_fields.h"

namespace cairn::dds {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;

void checkString(const std::string& s, const char* field, const MessageLimits& limits) {
  throwInputErrorUnless(s.size() <= limits.max_string,
                        std::string("header.") + field + ": " + std::to_string(s.size()) +
                            " characters, more than the limit " +
                            std::to_string(limits.max_string));
}

std::int64_t stampFromTime(std::int32_t sec, std::uint32_t nanosec) {
  throwInputErrorUnless(nanosec < kNsPerSecond,
                        "header.stamp.nanosec: " + std::to_string(nanosec) + " is not below 1e9");
  return static_cast<std::int64_t>(sec) * kNsPerSecond + static_cast<std::int64_t>(nanosec);
}

}  // namespace

std::int64_t nowNanoseconds() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void toTimeMsg(std::int64_t stamp_ns, std::int32_t* sec, std::uint32_t* nanosec) {
  std::int64_t s = stamp_ns / kNsPerSecond;
  std::int64_t ns = stamp_ns % kNsPerSecond;
  if (ns < 0) {
    ns += kNsPerSecond;
    --s;
  }
  throwInputErrorUnless(s >= std::numeric_limits<std::int32_t>::min() &&
                            s <= std::numeric_limits<std::int32_t>::max(),
                        "header stamp: " + std::to_string(stamp_ns) +
                            " ns does not fit builtin_interfaces/Time");
  *sec = static_cast<std::int32_t>(s);
  *nanosec = static_cast<std::uint32_t>(ns);
}

cairn_msgs::msg::Header toMsg(const MessageHeader& header) {
  cairn_msgs::msg::Header msg;
  toTimeMsg(header.stamp_ns, &msg.stamp().sec(), &msg.stamp().nanosec());
  msg.frame_id(header.frame_id);
  msg.scene_seq(header.scene_seq);
  msg.source(header.source);
  return msg;
}

MessageHeader fromMsg(const cairn_msgs::msg::Header& msg, const MessageLimits& limits) {
  MessageHeader header;
  detail::readHeader(msg.stamp().sec(), msg.stamp().nanosec(), msg.frame_id(), msg.scene_seq(),
                     msg.source(), limits, &header);
  return header;
}

std_msgs::msg::Header toStdHeader(const MessageHeader& header) {
  std_msgs::msg::Header msg;
  toTimeMsg(header.stamp_ns, &msg.stamp().sec(), &msg.stamp().nanosec());
  msg.frame_id(header.frame_id);
  return msg;
}

MessageHeader fromStdHeader(const std_msgs::msg::Header& msg, const MessageLimits& limits) {
  checkString(msg.frame_id(), "frame_id", limits);
  MessageHeader header;
  header.stamp_ns = stampFromTime(msg.stamp().sec(), msg.stamp().nanosec());
  header.frame_id = msg.frame_id();
  header.source.clear();
  return header;
}

}  // namespace cairn::dds
