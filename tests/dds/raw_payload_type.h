#pragma once
// A writer's type for tests that send payloads no type would write: raw bytes (the CDR
// encapsulation header included) under the DDS type name of a generated type.

#include <cstdint>
#include <cstring>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <functional>
#include <vector>

namespace cairn::dds::testing {

struct RawPayload {
  std::vector<unsigned char> bytes;
};

/// Writes RawPayload::bytes as they are under `Generated`'s type name and size bound; it never
/// reads (a writer-side type only).
template <class Generated>
class RawPayloadType : public eprosima::fastdds::dds::TopicDataType {
 public:
  using type = RawPayload;
  static constexpr bool kValidatesPayload = true;  // participant.h: registered as it is
  RawPayloadType() {
    const Generated generated;
    setName(generated.getName());
    m_typeSize = generated.m_typeSize;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& b = static_cast<RawPayload*>(data)->bytes;
    if (b.size() > payload->max_size) return false;
    std::memcpy(payload->data, b.data(), b.size());
    payload->length = static_cast<std::uint32_t>(b.size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override {
    return false;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] {
      return static_cast<std::uint32_t>(static_cast<RawPayload*>(data)->bytes.size());
    };
  }
  void* createData() override { return new RawPayload(); }
  void deleteData(void* data) override { delete static_cast<RawPayload*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

}  // namespace cairn::dds::testing
