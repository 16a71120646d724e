#pragma once
// Decodes fuzz bytes as a DDS sample payload (encapsulation + CDR) with the generated type, as a
// DataReader does before cairn's validation sees the message.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>
#include <optional>

namespace cairn::fuzz {

template <class PubSubType>
std::optional<typename PubSubType::type> decodeSample(const std::uint8_t* data, std::size_t size) {
  if (size < 4 || size > (16u << 20)) return std::nullopt;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  typename PubSubType::type msg;
  PubSubType type;
  try {
    if (!type.deserialize(&payload, &msg)) return std::nullopt;
  } catch (...) {  // Fast CDR's own exceptions: not cairn's code
    return std::nullopt;
  }
  return msg;
}

}  // namespace cairn::fuzz
