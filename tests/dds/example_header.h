#pragma once
// The message header the conversion and wire-type tests put on their samples: a fixed stamp
// (ns since the Unix epoch), the given scene sequence number, the example scene as source.

#include <cstdint>

#include "cairn/dds/message_header.h"

namespace cairn::dds::testing {

inline MessageHeader header(std::uint64_t seq) {
  MessageHeader h;
  h.stamp_ns = 1'700'000'000'123'456'789;
  h.scene_seq = seq;
  h.source = "examples/scene.pcd";
  return h;
}

}  // namespace cairn::dds::testing
