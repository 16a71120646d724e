#pragma once
/// @file
/// The support graph's wire type: a Fast DDS TopicDataType that writes a SupportGraph (with its
/// MessageHeader) straight into the CDR payload and reads a received payload straight into a
/// GraphMessage, without the generated cairn_msgs::msg::SupportGraph in between.
///
/// It is the same DDS type as the generated cairn_msgs::msg::SupportGraphPubSubType: the same
/// type name (cairn_msgs::msg::dds_::SupportGraph_) and the same bytes (the CDR encapsulation
/// header, then plain XCDR1 little-endian CDR of idl/dds/cairn_msgs/msg/SupportGraph.idl with
/// its alignment, relative to the end of the header), so a writer or reader of the generated
/// type (a ROS 2 node, a test, the recorder) interoperates with it. Reading checks everything
/// fromMsg(cairn_msgs::msg::SupportGraph) checks, with the same messages (both call the
/// functions of dds/src/graph_fields.h), plus the payload's own form: the encapsulation (only
/// CDR little-endian, 0x0001, is read; big-endian CDR and XCDR2 are rejected by name), bounds
/// (a truncated payload or a length beyond it) and booleans other than 0 or 1.
///
/// A rejected sample is still delivered: its GraphWireSample holds the error instead of the
/// graph, so a component logs and counts it (Fast DDS would drop a sample whose deserialize()
/// fails without a word).

#include <array>
#include <cstddef>
#include <cstdint>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <memory>
#include <string>
#include <vector>

#include "cairn/dds/graph_conversion.h"
#include "cairn/dds/message_limits.h"

namespace cairn::dds {

/// Bytes of the payload of `graph` for `header` (with the 4-byte encapsulation header).
/// @throws InputError as toMsg(graph, header).
std::size_t graphWireSize(const reasoning::SupportGraph& graph, const MessageHeader& header);

/// Writes the payload (encapsulation header + CDR) into `out`, which holds `capacity` bytes;
/// returns the bytes written, or 0 when they do not fit. @throws InputError as toMsg.
std::size_t writeGraphWire(const reasoning::SupportGraph& graph, const MessageHeader& header,
                           unsigned char* out, std::size_t capacity);

/// Storage a reader keeps between payloads (the sample edge sets' arrays on their way in).
struct GraphWireScratch {
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> indices;
};

/// Reads a payload of `length` bytes (encapsulation header + CDR) into *out, reusing its
/// storage (and *scratch's, when given); every field of *out is overwritten. Bytes after the
/// graph are ignored (as the generated type does).
/// @throws InputError naming the problem: as fromMsg(cairn_msgs::msg::SupportGraph), or the
///         payload's form (see the file comment). On InputError *out is valid but unspecified.
void readGraphWire(const unsigned char* data, std::size_t length, const MessageLimits& limits,
                   GraphMessage* out, GraphWireScratch* scratch = nullptr);

/// The sample of SupportGraphWireType. Writing: set() a graph and its header (kept by pointer:
/// they must outlive the write). Reading: graph() or, for a rejected sample, error().
class GraphWireSample {
 public:
  /// The graph to write next. Checks it as toMsg does and computes its size and the stamp's
  /// seconds / nanoseconds (serialize() writes them).
  /// @throws InputError as toMsg(graph, header).
  void set(const reasoning::SupportGraph& graph, const MessageHeader& header);
  const reasoning::SupportGraph* graphToWrite() const { return to_write_; }
  const MessageHeader* headerToWrite() const { return header_to_write_; }
  std::size_t sizeToWrite() const { return size_to_write_; }

  /// The received graph; null when the sample was rejected (see error()). A reader may take it
  /// (std::move) and keep it as long as it likes: the sample keeps the last two graphs it made
  /// and reads the next payload into one of them only once no one else holds it (its storage
  /// reused), else into a new graph.
  std::shared_ptr<GraphMessage>& graph() { return received_; }
  /// Why the received sample was rejected; empty when graph() holds it.
  const std::string& error() const { return error_; }
  /// The received sample's scene sequence number, also of a rejected one (0 when its header
  /// was not readable).
  std::uint64_t sceneSeq() const { return scene_seq_; }

  /// Reads a payload into graph(), or sets error() (used by SupportGraphWireType::deserialize).
  void receive(const unsigned char* data, std::size_t length, const MessageLimits& limits);

 private:
  const reasoning::SupportGraph* to_write_ = nullptr;
  const MessageHeader* header_to_write_ = nullptr;
  std::size_t size_to_write_ = 0;
  std::int32_t stamp_sec_to_write_ = 0;
  std::uint32_t stamp_nanosec_to_write_ = 0;
  friend class SupportGraphWireType;  // serialize() reads the prepared stamp
  GraphWireScratch scratch_;
  std::shared_ptr<GraphMessage> received_;
  std::array<std::shared_ptr<GraphMessage>, 2> made_;  // the last graphs made, for reuse
  std::size_t next_ = 0;                               // the slot a new graph goes to
  std::string error_;
  std::uint64_t scene_seq_ = 0;
};

/// The TopicDataType (see the file comment). Readers check samples against `limits`.
class SupportGraphWireType : public eprosima::fastdds::dds::TopicDataType {
 public:
  using type = GraphWireSample;
  /// The DDS type name, as the generated type's (ROS 2 naming).
  static constexpr const char* kTypeName = "cairn_msgs::msg::dds_::SupportGraph_";
  /// deserialize() never throws: a bad payload is a sample holding its error (participant.h).
  static constexpr bool kValidatesPayload = true;

  explicit SupportGraphWireType(MessageLimits limits = {});

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5 = false) override;

 private:
  MessageLimits limits_;
};

}  // namespace cairn::dds
