#pragma once
/// @file
/// Recordings as MCAP files (https://mcap.dev/spec, version 0: the rosbag2 storage format that
/// `ros2 bag` and Foxglove read), with the "ros2" profile: one schema per message type with
/// encoding "ros2msg" (the type's .msg text and, after "====" separators, every type it uses),
/// one channel per (DDS topic, type, writer) with message encoding "cdr" and the ROS 2 topic name
/// ("/cairn/grasp_schedule" for "rt/cairn/grasp_schedule"), and each sample's serialized bytes
/// exactly as they came off the wire (CDR encapsulation header + CDR body) as the message data;
/// log time = the recorder's receive time, publish time = the writer's source time (ns since the
/// Unix epoch). The channel metadata keeps what MCAP has no field for: the DDS topic and type
/// names and the writer's GUID (hex). Every message is written in a chunk of its own
/// (uncompressed, with its CRC-32 and a message index) and flushed, so a recorder that dies
/// loses at most that message; close() writes the data-end record (the data section's CRC),
/// the summary (schemas, channels, statistics, chunk indexes, metadata index, summary offsets)
/// and the footer. A "cairn" metadata record holds the RecordingHeader. docs/recording.md
/// describes the layout. No DDS types appear here.

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "cairn/recording/recording_file.h"

namespace cairn::recording {

/// True when `path` starts with the MCAP magic (0x89 "MCAP0" CR LF).
bool isMcapFile(const std::string& path);

/// Writes an MCAP recording message by message. Not thread-safe: callers serialize write().
class McapWriter {
 public:
  /// Creates (truncates) `path`; writes the magic, the header record (profile "ros2", library
  /// "cairn record") and the "cairn" metadata record with `header`.
  /// @throws InputError when the file cannot be written.
  McapWriter(const std::string& path, const RecordingHeader& header);
  /// Writes the summary and footer when close() was not called.
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Appends one sample (its schema and channel first, when new).
  /// @throws InputError when a name is longer than kMaxNameBytes, the sample is larger than
  ///         kMaxRecordBytes, more than 65535 channels are needed, or the write fails.
  void write(const RecordedSample& sample);
  /// Writes data end, summary and footer and closes the file (idempotent).
  /// @throws InputError on a write error.
  void close();
  std::uint64_t count() const { return count_; }
  const std::string& path() const { return path_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, index_offset, index_length, size;
    std::uint16_t channel;
  };
  void emit(const std::vector<std::uint8_t>& bytes);
  std::uint16_t schemaOf(const std::string& type_name);
  std::uint16_t channelOf(const RecordedSample& s);

  std::string path_;
  std::ofstream out_;
  std::uint64_t offset_ = 0;     // bytes written
  std::uint32_t data_crc_ = 0;   // CRC-32 of every byte written before the data end record
  std::uint64_t count_ = 0;
  bool closed_ = false;
  std::vector<std::uint8_t> metadata_record_;  // the "cairn" metadata record, for the index
  std::uint64_t metadata_offset_ = 0;
  std::map<std::string, std::uint16_t> schema_ids_;  // by DDS type name (0: no schema)
  std::vector<std::vector<std::uint8_t>> schema_records_;
  std::map<std::tuple<std::string, std::string, std::string>, std::uint16_t> channel_ids_;
  std::vector<std::vector<std::uint8_t>> channel_records_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::vector<ChunkIndex> chunks_;
  std::uint64_t start_time_ = 0, end_time_ = 0;
};

/// Reads and verifies an MCAP recording (of cairn record or any ros2-profile writer whose
/// chunks are uncompressed) into samples in file order. Topics without cairn's channel metadata
/// become "rt" + the ROS 2 topic, types "pkg::msg::dds_::Name_" from a "pkg/msg/Name" schema.
/// @throws InputError naming the file and byte offset when the magic is missing, a record is
/// cut or out of bounds, a CRC (chunk, data section, summary) does not match, a chunk is
/// compressed, a message names an unknown channel, or the footer or closing magic is missing
/// (truncated: the recorder did not finish).
Recording readMcap(const std::string& path);

}  // namespace cairn::recording
