// A reader of a generated type survives payloads that Fast CDR throws on (participant.h's
// GuardedType): without the guard the exception leaves the generated deserialize() inside Fast
// DDS's take, on its listener thread, and ends the process. Each refused payload, and a
// truncated one that the generated type declines, reaches the reader's payload_refused event
// with a reason naming the type, the size and the encapsulation.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <mutex>
#include <vector>

#include "cairn/dds/dds_settings.h"
#include "cairn/dds/participant.h"
#include "cairn_msgs/msg/TaskRequestPubSubTypes.h"
#include "process_harness.h"
#include "raw_payload_type.h"

namespace cairn::dds {
namespace {

using namespace std::chrono_literals;

using RawRequestType = testing::RawPayloadType<cairn_msgs::msg::TaskRequestPubSubType>;
using testing::RawPayload;

// The CDR bytes of a request, as the generated type writes them.
std::vector<unsigned char> bytesOf(cairn_msgs::msg::TaskRequest request) {
  cairn_msgs::msg::TaskRequestPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(&request, &payload));
  return std::vector<unsigned char>(payload.data, payload.data + payload.length);
}

TEST(GuardedType, RefusesWhatFastCdrThrowsOnAndReadsTheNextSample) {
  cairn_msgs::msg::TaskRequest good;
  good.request_id(7);
  good.target_id(3);
  const std::vector<unsigned char> good_bytes = bytesOf(good);

  // The guarded type itself: the generated one throws on these.
  std::vector<std::vector<unsigned char>> bad;
  bad.push_back(good_bytes);
  bad.back()[0] = 0x01;  // a non-zero first byte of the encapsulation
  bad.push_back(good_bytes);
  bad.back()[1] = 0x07;  // XCDR2 (PLAIN_CDR2, little endian)
  const std::vector<std::string> expected = {
      "cairn_msgs::msg::dds_::TaskRequest_: " + std::to_string(good_bytes.size()) +
          "-byte payload refused (",
      "encapsulation 0x0101 (unknown)", "encapsulation 0x0007 (XCDR2 little-endian)",
      "truncated or malformed CDR"};
  for (const auto& b : bad) {
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(b.size()));
    std::memcpy(payload.data, b.data(), b.size());
    payload.length = static_cast<std::uint32_t>(b.size());
    cairn_msgs::msg::TaskRequest out;
    cairn_msgs::msg::TaskRequestPubSubType generated;
    EXPECT_ANY_THROW(generated.deserialize(&payload, &out));
    GuardedType<cairn_msgs::msg::TaskRequestPubSubType> guarded;
    EXPECT_FALSE(guarded.deserialize(&payload, &out));
  }

  // A truncated payload: the generated type declines it without throwing.
  bad.push_back({good_bytes.begin(), good_bytes.begin() + 6});

  // And on the wire: a reader gets the good sample after the bad ones, in a process that lives,
  // and hears of each bad one.
  constexpr int kDomain = 119;
  Participant writer_side(testing::loopbackSettings(kDomain), "guarded_writer");
  Participant reader_side(testing::loopbackSettings(kDomain), "guarded_reader");
  std::mutex mutex;
  std::vector<std::uint32_t> received;
  std::vector<std::string> refused;
  EndpointEvents events;
  events.payload_refused = [&](const std::string& reason) {
    std::lock_guard<std::mutex> lock(mutex);
    refused.push_back(reason);
  };
  Reader<cairn_msgs::msg::TaskRequestPubSubType> reader(
      reader_side, reader_side.settings().topic(kRequestTopic), kRequestReaderProfile,
      [&](cairn_msgs::msg::TaskRequest&& r, const SampleMeta&) {
        std::lock_guard<std::mutex> lock(mutex);
        received.push_back(r.request_id());
      },
      events);
  Writer<RawRequestType> writer(writer_side, writer_side.settings().topic(kRequestTopic),
                                kRequestWriterProfile);
  ASSERT_TRUE(writer.waitForMatched(1, 60s));
  ASSERT_TRUE(reader.waitForMatched(1, 60s));
  // Each bad sample acknowledged (in the reader's history, its listener taking it) before the
  // next is written: the histories keep the last sample only.
  for (const auto& b : bad) {
    ASSERT_TRUE(writer.write(RawPayload{b}));
    ASSERT_TRUE(writer.waitForAcknowledgments(60s));
  }
  ASSERT_TRUE(writer.write(RawPayload{good_bytes}));
  ASSERT_TRUE(testing::waitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return !received.empty();
      },
      60s));
  ASSERT_TRUE(writer.waitForAcknowledgments(60s));
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(received, std::vector<std::uint32_t>{7});
  ASSERT_EQ(refused.size(), 3u);
  EXPECT_EQ(refused[0].rfind(expected[0], 0), 0u) << refused[0];
  EXPECT_NE(refused[0].find(expected[1]), std::string::npos) << refused[0];
  EXPECT_NE(refused[1].find(expected[2]), std::string::npos) << refused[1];
  EXPECT_NE(refused[2].find("6-byte payload refused (" + expected[3] + ")"), std::string::npos)
      << refused[2];
}

}  // namespace
}  // namespace cairn::dds
