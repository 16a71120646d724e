#include "cairn/recording/mcap_file.h"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>

#include "cairn/core/error.h"
#include "ros2msg_schemas.h"

namespace cairn::recording {
namespace {

const std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// Opcodes (MCAP spec, version 0).
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// ---- writing: little-endian fields into a byte buffer
struct Bytes {
  std::vector<std::uint8_t> b;
  void u8(std::uint8_t v) { b.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  void raw(const std::vector<std::uint8_t>& v) { b.insert(b.end(), v.begin(), v.end()); }
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
};

// A record: opcode, u64 length, content.
std::vector<std::uint8_t> record(Op op, const Bytes& content) {
  Bytes r;
  r.u8(op);
  r.u64(content.b.size());
  r.raw(content.b);
  return r.b;
}

// A map<string, string> field: u32 byte length, then key/value strings.
void putStringMap(Bytes* out, const std::vector<std::pair<std::string, std::string>>& m) {
  Bytes entries;
  for (const auto& [k, v] : m) {
    entries.str(k);
    entries.str(v);
  }
  out->u32(static_cast<std::uint32_t>(entries.b.size()));
  out->raw(entries.b);
}

std::string hex(const std::uint8_t* p, std::size_t n) {
  std::string s;
  char buf[3];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%02x", p[i]);
    s += buf;
  }
  return s;
}

// "/cairn/support_graph" for "rt/cairn/support_graph" (ROS 2's topic mangling); else unchanged.
std::string rosTopic(const std::string& dds_topic) {
  return dds_topic.rfind("rt/", 0) == 0 ? dds_topic.substr(2) : dds_topic;
}

// ---- reading: bounds-checked little-endian fields
class Cursor {
 public:
  Cursor(const std::uint8_t* p, std::size_t n, std::string what, std::size_t base)
      : p_(p), n_(n), what_(std::move(what)), base_(base) {}
  std::uint64_t get(int bytes) {
    need(bytes);
    std::uint64_t v = 0;
    for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p_[at_ + i];
    at_ += bytes;
    return v;
  }
  std::string str() {
    const std::uint64_t n = get(4);
    throwInputErrorUnless(n <= kMaxNameBytes * 64, where() + ": a string of " +
                                                       std::to_string(n) + " bytes is too long");
    need(n);
    std::string s(reinterpret_cast<const char*>(p_ + at_), n);
    at_ += n;
    return s;
  }
  std::vector<std::pair<std::string, std::string>> stringMap() {
    const std::uint64_t n = get(4);
    need(n);
    Cursor m(p_ + at_, n, what_, base_ + at_);
    at_ += n;
    std::vector<std::pair<std::string, std::string>> out;
    while (!m.done()) {
      std::string k = m.str();
      out.emplace_back(std::move(k), m.str());
    }
    return out;
  }
  const std::uint8_t* take(std::uint64_t n) {
    need(n);
    const std::uint8_t* at = p_ + at_;
    at_ += n;
    return at;
  }
  std::size_t remaining() const { return n_ - at_; }
  std::size_t offset() const { return base_ + at_; }
  bool done() const { return at_ == n_; }
  std::string where() const { return what_ + " at byte " + std::to_string(base_ + at_); }

 private:
  void need(std::uint64_t len) {
    throwInputErrorUnless(len <= n_ - at_, where() + ": truncated (a field runs past the end)");
  }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t at_ = 0;
  std::string what_;
  std::size_t base_;
};

struct ChannelInfo {
  std::string topic;
  std::string type_name;
  std::array<std::uint8_t, 16> writer{};
};

struct ReadState {
  std::map<std::uint16_t, std::string> schema_names;  // id -> schema name
  std::map<std::uint16_t, ChannelInfo> channels;
  Recording rec;
  bool header_seen = false;
};

std::array<std::uint8_t, 16> parseGuid(const std::string& h, const std::string& where) {
  throwInputErrorUnless(h.size() == 32 && h.find_first_not_of("0123456789abcdefABCDEF") ==
                                              std::string::npos,
                        where + ": channel metadata dds_writer '" + h +
                            "' is not a GUID of 32 hex digits");
  std::array<std::uint8_t, 16> g{};
  for (std::size_t i = 0; i < 16; ++i) {
    g[i] = static_cast<std::uint8_t>(std::strtoul(h.substr(2 * i, 2).c_str(), nullptr, 16));
  }
  return g;
}

// One record of the data section (top level or inside a chunk).
void readRecord(std::uint8_t op, Cursor& c, ReadState* st, const std::string& where) {
  switch (op) {
    case kHeader: {
      const std::string profile = c.str();
      st->rec.header.tool = c.str();
      st->header_seen = true;
      (void)profile;
      break;
    }
    case kSchema: {
      const auto id = static_cast<std::uint16_t>(c.get(2));
      st->schema_names[id] = c.str();
      break;
    }
    case kChannel: {
      const auto id = static_cast<std::uint16_t>(c.get(2));
      const auto schema = static_cast<std::uint16_t>(c.get(2));
      ChannelInfo info;
      const std::string topic = c.str();
      c.str();  // message encoding
      const auto meta = c.stringMap();
      info.topic = topic.rfind('/', 0) == 0 ? "rt" + topic : topic;
      if (auto it = st->schema_names.find(schema); it != st->schema_names.end()) {
        info.type_name = detail::ddsTypeName(it->second);
        if (info.type_name.empty()) info.type_name = it->second;
      }
      for (const auto& [k, v] : meta) {
        if (k == "dds_topic") info.topic = v;
        if (k == "dds_type") info.type_name = v;
        if (k == "dds_writer") info.writer = parseGuid(v, where);
      }
      st->channels[id] = std::move(info);
      break;
    }
    case kMessage: {
      const auto channel = static_cast<std::uint16_t>(c.get(2));
      c.get(4);  // sequence
      RecordedSample s;
      s.receive_time_ns = static_cast<std::int64_t>(c.get(8));
      s.source_time_ns = static_cast<std::int64_t>(c.get(8));
      const auto it = st->channels.find(channel);
      throwInputErrorUnless(it != st->channels.end(),
                            where + ": a message on channel " + std::to_string(channel) +
                                ", which no channel record declared before it");
      s.topic = it->second.topic;
      s.type_name = it->second.type_name;
      s.writer = it->second.writer;
      const std::size_t n = c.remaining();
      const std::uint8_t* p = c.take(n);
      s.payload.assign(p, p + n);
      st->rec.samples.push_back(std::move(s));
      break;
    }
    case kMetadata: {
      if (c.str() != "cairn") break;
      for (const auto& [k, v] : c.stringMap()) {
        if (k == "created") st->rec.header.created = v;
        if (k == "domain_id") st->rec.header.domain_id = std::atoi(v.c_str());
        if (k == "topic_prefix") st->rec.header.topic_prefix = v;
        if (k == "topics") {
          const nlohmann::json j = nlohmann::json::parse(v, nullptr, false);
          if (j.is_array()) {
            for (const auto& t : j) {
              if (t.is_string()) st->rec.header.topics.push_back(t);
            }
          }
        }
      }
      break;
    }
    default:
      break;  // indexes, attachments and future records: not needed to read the samples
  }
}

}  // namespace

bool isMcapFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char m[8] = {};
  in.read(m, 8);
  return in.gcount() == 8 && std::memcmp(m, kMagic, 8) == 0;
}

McapWriter::McapWriter(const std::string& path, const RecordingHeader& header)
    : path_(path), out_(path, std::ios::binary | std::ios::trunc) {
  throwInputErrorUnless(out_.good(), path + ": cannot be written");
  emit(std::vector<std::uint8_t>(kMagic, kMagic + 8));
  Bytes h;
  h.str("ros2");
  h.str(header.tool);
  emit(record(kHeader, h));
  Bytes m;
  m.str("cairn");
  putStringMap(&m, {{"format", "mcap (cairn record)"},
                    {"created", header.created},
                    {"domain_id", std::to_string(header.domain_id)},
                    {"topic_prefix", header.topic_prefix},
                    {"topics", nlohmann::json(header.topics).dump()}});
  metadata_record_ = record(kMetadata, m);
  metadata_offset_ = offset_;
  emit(metadata_record_);
  out_.flush();
  throwInputErrorUnless(out_.good(), path + ": write failed");
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {
    // Destructors do not throw; the file then reads as truncated.
  }
}

void McapWriter::emit(const std::vector<std::uint8_t>& bytes) {
  out_.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  data_crc_ = crc32(bytes.data(), bytes.size(), data_crc_);
  offset_ += bytes.size();
}

std::uint16_t McapWriter::schemaOf(const std::string& type_name) {
  if (auto it = schema_ids_.find(type_name); it != schema_ids_.end()) return it->second;
  const std::string ros2 = detail::ros2TypeName(type_name);
  const std::string text = ros2.empty() ? "" : detail::ros2msgSchema(ros2);
  std::uint16_t id = 0;  // no schema: a type cairn has no .msg for
  if (!text.empty()) {
    id = static_cast<std::uint16_t>(schema_records_.size() + 1);
    Bytes s;
    s.u16(id);
    s.str(ros2);
    s.str("ros2msg");
    s.str(text);  // data: u32 length + bytes, as a string
    schema_records_.push_back(record(kSchema, s));
    emit(schema_records_.back());
  }
  schema_ids_[type_name] = id;
  return id;
}

std::uint16_t McapWriter::channelOf(const RecordedSample& s) {
  const std::string writer = hex(s.writer.data(), s.writer.size());
  const auto key = std::make_tuple(s.topic, s.type_name, writer);
  if (auto it = channel_ids_.find(key); it != channel_ids_.end()) return it->second;
  throwInputErrorUnless(channel_records_.size() < 65535,
                        path_ + ": more than 65535 channels (topic, type, writer)");
  const std::uint16_t schema = schemaOf(s.type_name);
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  Bytes c;
  c.u16(id);
  c.u16(schema);
  c.str(rosTopic(s.topic));
  c.str("cdr");
  putStringMap(&c, {{"dds_topic", s.topic}, {"dds_type", s.type_name}, {"dds_writer", writer}});
  channel_records_.push_back(record(kChannel, c));
  emit(channel_records_.back());
  channel_ids_[key] = id;
  return id;
}

void McapWriter::write(const RecordedSample& s) {
  throwInputErrorUnless(!closed_, path_ + ": the recording is closed");
  throwInputErrorUnless(s.topic.size() <= kMaxNameBytes && s.type_name.size() <= kMaxNameBytes,
                        path_ + ": topic or type name longer than " +
                            std::to_string(kMaxNameBytes) + " bytes");
  throwInputErrorUnless(s.payload.size() <= kMaxRecordBytes,
                        path_ + ": a sample of " + std::to_string(s.payload.size()) +
                            " bytes is larger than a record may be");
  const std::uint16_t channel = channelOf(s);
  const auto log_time = static_cast<std::uint64_t>(s.receive_time_ns);
  Bytes m;
  m.u16(channel);
  m.u32(static_cast<std::uint32_t>(count_));
  m.u64(log_time);
  m.u64(static_cast<std::uint64_t>(s.source_time_ns));
  m.raw(s.payload);
  const std::vector<std::uint8_t> message = record(kMessage, m);

  Bytes chunk;
  chunk.u64(log_time);  // message start and end time: the one message's
  chunk.u64(log_time);
  chunk.u64(message.size());
  chunk.u32(crc32(message.data(), message.size()));
  chunk.str("");  // no compression
  chunk.u64(message.size());
  chunk.raw(message);
  const std::vector<std::uint8_t> chunk_record = record(kChunk, chunk);
  ChunkIndex index{log_time, log_time, offset_, chunk_record.size(), 0, 0, message.size(), channel};
  emit(chunk_record);

  Bytes mi;
  mi.u16(channel);
  mi.u32(16);  // one (log time, offset in the chunk's records) pair
  mi.u64(log_time);
  mi.u64(0);
  const std::vector<std::uint8_t> message_index = record(kMessageIndex, mi);
  index.index_offset = offset_;
  index.index_length = message_index.size();
  emit(message_index);
  out_.flush();
  throwInputErrorUnless(out_.good(), path_ + ": write failed");

  chunks_.push_back(index);
  if (count_ == 0 || log_time < start_time_) start_time_ = log_time;
  if (count_ == 0 || log_time > end_time_) end_time_ = log_time;
  ++channel_counts_[channel];
  ++count_;
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  Bytes de;
  de.u32(data_crc_);
  emit(record(kDataEnd, de));

  // Summary: groups of schemas, channels, statistics, chunk indexes, metadata index; then the
  // summary offsets and the footer. The summary CRC runs from here through the footer's
  // summary_offset_start.
  const std::uint64_t summary_start = offset_;
  std::uint32_t summary_crc = 0;
  std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;
  auto group = [&](std::uint8_t op, const std::vector<std::vector<std::uint8_t>>& records) {
    if (records.empty()) return;
    const std::uint64_t start = offset_;
    for (const auto& r : records) {
      emit(r);
      summary_crc = crc32(r.data(), r.size(), summary_crc);
    }
    groups.emplace_back(op, start, offset_ - start);
  };
  group(kSchema, schema_records_);
  group(kChannel, channel_records_);
  Bytes stats;
  stats.u64(count_);
  stats.u16(static_cast<std::uint16_t>(schema_records_.size()));
  stats.u32(static_cast<std::uint32_t>(channel_records_.size()));
  stats.u32(0);  // attachments
  stats.u32(1);  // metadata: "cairn"
  stats.u32(static_cast<std::uint32_t>(chunks_.size()));
  stats.u64(start_time_);
  stats.u64(end_time_);
  Bytes counts;
  for (const auto& [channel, n] : channel_counts_) {
    counts.u16(channel);
    counts.u64(n);
  }
  stats.u32(static_cast<std::uint32_t>(counts.b.size()));
  stats.raw(counts.b);
  group(kStatistics, {record(kStatistics, stats)});
  std::vector<std::vector<std::uint8_t>> chunk_indexes;
  for (const ChunkIndex& c : chunks_) {
    Bytes ci;
    ci.u64(c.start_time);
    ci.u64(c.end_time);
    ci.u64(c.offset);
    ci.u64(c.length);
    ci.u32(10);  // one (channel, message index offset) pair
    ci.u16(c.channel);
    ci.u64(c.index_offset);
    ci.u64(c.index_length);
    ci.str("");
    ci.u64(c.size);  // compressed size = uncompressed size
    ci.u64(c.size);
    chunk_indexes.push_back(record(kChunkIndex, ci));
  }
  group(kChunkIndex, chunk_indexes);
  Bytes mdi;
  mdi.u64(metadata_offset_);
  mdi.u64(metadata_record_.size());
  mdi.str("cairn");
  group(kMetadataIndex, {record(kMetadataIndex, mdi)});

  const std::uint64_t summary_offset_start = offset_;
  for (const auto& [op, start, length] : groups) {
    Bytes so;
    so.u8(op);
    so.u64(start);
    so.u64(length);
    const std::vector<std::uint8_t> r = record(kSummaryOffset, so);
    emit(r);
    summary_crc = crc32(r.data(), r.size(), summary_crc);
  }
  Bytes footer;
  footer.u8(kFooter);
  footer.u64(20);
  footer.u64(summary_start);
  footer.u64(summary_offset_start);
  summary_crc = crc32(footer.b.data(), footer.b.size(), summary_crc);
  footer.u32(summary_crc);
  emit(footer.b);
  emit(std::vector<std::uint8_t>(kMagic, kMagic + 8));
  out_.flush();
  const bool ok = out_.good();
  out_.close();
  throwInputErrorUnless(ok, path_ + ": write failed");
}

Recording readMcap(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  throwInputErrorUnless(in.good(), path + ": cannot be read");
  const std::vector<std::uint8_t> data((std::istreambuf_iterator<char>(in)),
                                       std::istreambuf_iterator<char>());
  const std::string what = path + " (MCAP)";
  throwInputErrorUnless(data.size() >= 8 && std::memcmp(data.data(), kMagic, 8) == 0,
                        what + ": no MCAP magic (not an MCAP file)");
  ReadState st;
  std::size_t at = 8;
  bool footer = false;
  bool summary = false;        // past the data end record
  std::uint64_t summary_start = 0;
  while (at < data.size()) {
    const std::string where = what + ": record at byte " + std::to_string(at);
    throwInputErrorUnless(data.size() - at >= 9, where + ": truncated (record header cut)");
    const std::uint8_t op = data[at];
    std::uint64_t length = 0;
    for (int i = 7; i >= 0; --i) length = (length << 8) | data[at + 1 + i];
    throwInputErrorUnless(length <= std::uint64_t{kMaxRecordBytes} + (1u << 20),
                          where + ": record length " + std::to_string(length) + " out of bounds");
    throwInputErrorUnless(data.size() - at - 9 >= length,
                          where + ": truncated (the file ends inside the record)");
    Cursor c(&data[at + 9], length, what, at + 9);
    const std::size_t record_start = at;
    at += 9 + length;
    if (op == kFooter) {
      summary_start = c.get(8);
      const std::uint64_t summary_offset_start = c.get(8);
      const std::uint32_t crc = static_cast<std::uint32_t>(c.get(4));
      (void)summary_offset_start;
      if (crc != 0 && summary_start != 0) {
        throwInputErrorUnless(summary_start <= record_start,
                              where + ": the footer's summary start is past the footer");
        const std::uint32_t actual =
            crc32(&data[summary_start], record_start + 9 + 16 - summary_start);
        throwInputErrorUnless(crc == actual, where + ": summary CRC mismatch (modified file)");
      }
      footer = true;
      break;
    }
    if (op == kDataEnd) {
      const std::uint32_t crc = static_cast<std::uint32_t>(c.get(4));
      if (crc != 0) {
        throwInputErrorUnless(crc == crc32(data.data(), record_start),
                              where + ": data section CRC mismatch (modified file)");
      }
      summary = true;
      continue;
    }
    if (summary) continue;  // summary records repeat what the data section held
    if (op == kChunk) {
      c.get(8);  // message start time
      c.get(8);  // message end time
      const std::uint64_t size = c.get(8);
      const std::uint32_t crc = static_cast<std::uint32_t>(c.get(4));
      const std::string compression = c.str();
      throwInputErrorUnless(compression.empty(), where + ": a chunk compressed with '" +
                                                     compression + "' (only uncompressed "
                                                     "chunks are read)");
      const std::uint64_t n = c.get(8);
      throwInputErrorUnless(n == size, where + ": chunk sizes disagree");
      const std::uint8_t* records = c.take(n);
      if (crc != 0) {
        throwInputErrorUnless(crc == crc32(records, n), where + ": chunk CRC mismatch (the chunk "
                                                                "was modified)");
      }
      Cursor inner(records, n, what, c.offset() - n);
      while (!inner.done()) {
        const std::string inner_where = inner.where();
        const auto inner_op = static_cast<std::uint8_t>(inner.get(1));
        const std::uint64_t len = inner.get(8);
        Cursor r(inner.take(len), len, what, inner.offset() - len);
        readRecord(inner_op, r, &st, inner_where);
      }
      continue;
    }
    if (op == kHeader && st.header_seen) {
      throw InputError(where + ": a second header record");
    }
    throwInputErrorUnless(op == kHeader || st.header_seen,
                          where + ": the first record is not the header");
    readRecord(op, c, &st, where);
  }
  throwInputErrorUnless(footer, what + ": truncated (no footer after " +
                                    std::to_string(st.rec.samples.size()) +
                                    " messages; the recorder did not finish)");
  throwInputErrorUnless(data.size() - at == 8 && std::memcmp(&data[at], kMagic, 8) == 0,
                        what + ": no closing magic after the footer (truncated or damaged)");
  return std::move(st.rec);
}

}  // namespace cairn::recording
