#pragma once
/// @file
/// The recording file of `cairn record` / `cairn replay` ("cairn-recording/1"), documented in
/// docs/recording.md: a header line, then one length-prefixed, CRC-32-protected record per
/// received DDS sample (topic, type name, receive time, source time, writer GUID and the sample's
/// serialized bytes exactly as they came off the wire: CDR encapsulation header + CDR body), then
/// a trailer with the record count. Any change of a byte, a cut anywhere (also at a record
/// boundary) or a missing trailer is detected by the reader. No DDS types appear here.

#include <array>
#include <cstdint>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cairn/core/limits.h"

namespace cairn::recording {

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320, initial and final XOR 0xFFFFFFFF) of
/// `size` bytes, continuing from `crc` (0 to start). crc32("123456789") = 0xCBF43926.
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

/// One recorded sample.
struct RecordedSample {
  std::string topic;      ///< DDS topic name, e.g. "rt/cairn/grasp_schedule"
  std::string type_name;  ///< DDS type name, e.g. "cairn_msgs::msg::dds_::GraspSchedule_"
  std::int64_t receive_time_ns = 0;  ///< recorder's clock, ns since the Unix epoch
  std::int64_t source_time_ns = 0;   ///< writer's source timestamp, ns since the Unix epoch
  std::array<std::uint8_t, 16> writer{};  ///< the writer's GUID
  std::vector<std::uint8_t> payload;      ///< serialized sample (encapsulation + CDR)
};

/// The header line's JSON object: {"format": "cairn-recording/1", ...}. Fields other than
/// "format" are informational (who recorded, when, which domain and topics).
struct RecordingHeader {
  static constexpr const char* kFormat = "cairn-recording/1";
  std::string created;            ///< UTC time of the start, ISO 8601
  int domain_id = 0;
  std::string topic_prefix;
  std::vector<std::string> topics;  ///< topic names subscribed to
  std::string tool = "cairn record";
};

/// A whole recording as read back.
struct Recording {
  RecordingHeader header;
  std::vector<RecordedSample> samples;  ///< in the order they were written (receive order)
};

/// Upper bounds the reader enforces (a larger value means a damaged or hostile file).
inline constexpr std::uint32_t kMaxRecordBytes = 256u << 20;  ///< body of one record
inline constexpr std::uint32_t kMaxNameBytes =
    static_cast<std::uint32_t>(limits::kMaxNameBytes);  ///< topic or type name (4096)

/// Writes a recording record by record; every record is flushed at once so that a recorder that
/// dies loses at most the record being written (the file then lacks its trailer and reads as
/// truncated). Not thread-safe: callers serialize write().
class RecordingWriter {
 public:
  /// Creates (truncates) `path` and writes the header line.
  /// @throws InputError when the file cannot be written.
  RecordingWriter(const std::string& path, const RecordingHeader& header);
  /// Writes the trailer when close() was not called.
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  /// Appends one record. @throws InputError when a name is longer than kMaxNameBytes, the record
  /// is larger than kMaxRecordBytes, or the write fails.
  void write(const RecordedSample& sample);
  /// Writes the trailer and closes the file (idempotent). @throws InputError on a write error.
  void close();
  /// Records written so far.
  std::uint64_t count() const { return count_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ofstream out_;
  std::uint64_t count_ = 0;
  bool closed_ = false;
};

/// Reads and verifies a whole recording: an MCAP file (mcap_file.h: readMcap) when it starts
/// with the MCAP magic, otherwise a "cairn-recording/1" file as below.
/// @throws InputError naming the file and the byte offset when the file is not a
///         "cairn-recording/1" recording, a header or record CRC does not match (tampered), a
///         length is out of bounds, the file ends inside a record or without its trailer
///         (truncated), the trailer's count differs from the records read, or bytes follow the
///         trailer.
Recording readRecording(const std::string& path);

/// The header line's JSON object.
nlohmann::json toJson(const RecordingHeader& header);

}  // namespace cairn::recording
