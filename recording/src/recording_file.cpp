#include "cairn/recording/recording_file.h"

#include <cstdio>
#include <cstring>
#include <iterator>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/core/json_read.h"
#include "cairn/recording/mcap_file.h"

namespace cairn::recording {
namespace {

constexpr std::uint32_t kRecordMagic = 0x31535243u;   // "CRS1" little-endian
constexpr std::uint32_t kTrailerMagic = 0x31455243u;  // "CRE1" little-endian
constexpr std::size_t kMaxHeaderLine = 1u << 16;

void putU16(std::vector<std::uint8_t>* b, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) b->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void putU32(std::vector<std::uint8_t>* b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void putU64(std::vector<std::uint8_t>* b, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

std::uint64_t getLE(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

std::string hex8(std::uint32_t v) {
  char buf[9];
  std::snprintf(buf, sizeof buf, "%08x", v);
  return buf;
}

/// Sequential reader of a record body with bounds checks.
class BodyReader {
 public:
  BodyReader(const std::uint8_t* p, std::size_t n, std::string where)
      : p_(p), n_(n), where_(std::move(where)) {}
  std::uint64_t get(int bytes) {
    need(bytes);
    const std::uint64_t v = getLE(p_ + at_, bytes);
    at_ += bytes;
    return v;
  }
  std::string string(std::size_t len) {
    need(len);
    std::string s(reinterpret_cast<const char*>(p_ + at_), len);
    at_ += len;
    return s;
  }
  void bytes(std::uint8_t* out, std::size_t len) {
    need(len);
    if (len > 0) std::memcpy(out, p_ + at_, len);  // out may be null for an empty payload
    at_ += len;
  }
  bool done() const { return at_ == n_; }
  std::size_t left() const { return n_ - at_; }

 private:
  void need(std::size_t len) {
    throwInputErrorUnless(len <= n_ - at_, where_ + ": a field runs past the end of its record");
  }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t at_ = 0;
  std::string where_;
};

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  const auto* p = static_cast<const std::uint8_t*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

nlohmann::json toJson(const RecordingHeader& h) {
  return {{"format", RecordingHeader::kFormat}, {"created", h.created},
          {"domain_id", h.domain_id},          {"topic_prefix", h.topic_prefix},
          {"topics", h.topics},                {"tool", h.tool}};
}

RecordingWriter::RecordingWriter(const std::string& path, const RecordingHeader& header)
    : path_(path), out_(path, std::ios::binary | std::ios::trunc) {
  throwInputErrorUnless(out_.good(), path + ": cannot be written");
  const std::string json = toJson(header).dump();
  out_ << RecordingHeader::kFormat << ' ' << hex8(crc32(json.data(), json.size())) << ' ' << json
       << '\n';
  out_.flush();
  throwInputErrorUnless(out_.good(), path + ": write failed");
}

RecordingWriter::~RecordingWriter() {
  try {
    close();
  } catch (...) {
    // Destructors do not throw; the file then reads as truncated.
  }
}

void RecordingWriter::write(const RecordedSample& s) {
  throwInputErrorUnless(!closed_, path_ + ": the recording is closed");
  throwInputErrorUnless(s.topic.size() <= kMaxNameBytes && s.type_name.size() <= kMaxNameBytes,
                        path_ + ": topic or type name longer than " +
                            std::to_string(kMaxNameBytes) + " bytes");
  std::vector<std::uint8_t> body;
  body.reserve(64 + s.topic.size() + s.type_name.size() + s.payload.size());
  putU16(&body, static_cast<std::uint16_t>(s.topic.size()));
  body.insert(body.end(), s.topic.begin(), s.topic.end());
  putU16(&body, static_cast<std::uint16_t>(s.type_name.size()));
  body.insert(body.end(), s.type_name.begin(), s.type_name.end());
  putU64(&body, static_cast<std::uint64_t>(s.receive_time_ns));
  putU64(&body, static_cast<std::uint64_t>(s.source_time_ns));
  body.insert(body.end(), s.writer.begin(), s.writer.end());
  throwInputErrorUnless(s.payload.size() <= kMaxRecordBytes - body.size() - 4,
                        path_ + ": a sample of " + std::to_string(s.payload.size()) +
                            " bytes is larger than a record may be");
  putU32(&body, static_cast<std::uint32_t>(s.payload.size()));
  body.insert(body.end(), s.payload.begin(), s.payload.end());
  std::vector<std::uint8_t> head;
  putU32(&head, kRecordMagic);
  putU32(&head, static_cast<std::uint32_t>(body.size()));
  std::vector<std::uint8_t> tail;
  putU32(&tail, crc32(body.data(), body.size()));
  out_.write(reinterpret_cast<const char*>(head.data()), head.size());
  out_.write(reinterpret_cast<const char*>(body.data()), body.size());
  out_.write(reinterpret_cast<const char*>(tail.data()), tail.size());
  out_.flush();
  throwInputErrorUnless(out_.good(), path_ + ": write failed");
  ++count_;
}

void RecordingWriter::close() {
  if (closed_) return;
  closed_ = true;
  std::vector<std::uint8_t> body;
  putU64(&body, count_);
  std::vector<std::uint8_t> rec;
  putU32(&rec, kTrailerMagic);
  putU32(&rec, static_cast<std::uint32_t>(body.size()));
  rec.insert(rec.end(), body.begin(), body.end());
  putU32(&rec, crc32(body.data(), body.size()));
  out_.write(reinterpret_cast<const char*>(rec.data()), rec.size());
  out_.flush();
  const bool ok = out_.good();
  out_.close();
  throwInputErrorUnless(ok, path_ + ": write failed");
}

Recording readRecording(const std::string& path) {
  if (isMcapFile(path)) return readMcap(path);
  const std::string bytes =
      readInputFile(path, limits::kMaxRecordingFileBytes, "kMaxRecordingFileBytes");
  struct Bytes {  // the file's bytes, viewed as unsigned
    const std::uint8_t* p;
    std::size_t n;
    std::size_t size() const { return n; }
    const std::uint8_t& operator[](std::size_t i) const { return p[i]; }
  } const data{reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()};
  const std::string what = path + " (cairn recording)";

  // Header line.
  std::size_t eol = 0;
  while (eol < data.size() && eol < kMaxHeaderLine && data[eol] != '\n') ++eol;
  throwInputErrorUnless(eol < data.size() && data[eol] == '\n',
                        what + ": no header line (not a recording, or truncated)");
  const std::string line(bytes, 0, eol);
  const std::string prefix = std::string(RecordingHeader::kFormat) + ' ';
  throwInputErrorUnless(line.compare(0, prefix.size(), prefix) == 0 &&
                            line.size() > prefix.size() + 9 && line[prefix.size() + 8] == ' ',
                        what + ": the header line does not start with \"" + prefix +
                            "<crc> \" (not a cairn-recording/1 file)");
  const std::string crc_text = line.substr(prefix.size(), 8);
  const std::string json_text = line.substr(prefix.size() + 9);
  throwInputErrorUnless(crc_text == hex8(crc32(json_text.data(), json_text.size())),
                        what + ": header CRC mismatch (the file was modified)");
  Recording rec;
  try {
    const nlohmann::json j = nlohmann::json::parse(json_text);
    throwInputErrorUnless(j.is_object() && j.value("format", "") == RecordingHeader::kFormat,
                          "format is not " + std::string(RecordingHeader::kFormat));
    rec.header.created = j.value("created", "");
    rec.header.domain_id = j.value("domain_id", 0);
    rec.header.topic_prefix = j.value("topic_prefix", "");
    rec.header.topics = j.value("topics", std::vector<std::string>{});
    rec.header.tool = j.value("tool", "");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(what + ": header: " + e.what());
  } catch (const InputError& e) {
    throw InputError(what + ": header: " + e.what());
  }

  // Records.
  std::size_t at = eol + 1;
  bool trailer = false;
  while (at < data.size()) {
    const std::string where = what + ": record " + std::to_string(rec.samples.size()) +
                              " at byte " + std::to_string(at);
    throwInputErrorUnless(data.size() - at >= 8, where + ": truncated (record header cut)");
    const std::uint32_t magic = static_cast<std::uint32_t>(getLE(&data[at], 4));
    const std::uint32_t length = static_cast<std::uint32_t>(getLE(&data[at + 4], 4));
    throwInputErrorUnless(magic == kRecordMagic || magic == kTrailerMagic,
                          where + ": bad record marker (damaged or modified file)");
    throwInputErrorUnless(length <= kMaxRecordBytes,
                          where + ": record length " + std::to_string(length) + " out of bounds");
    throwInputErrorUnless(data.size() - at - 8 >= std::size_t{length} + 4,
                          where + ": truncated (the file ends inside the record)");
    const std::uint8_t* body = &data[at + 8];
    const std::uint32_t crc = static_cast<std::uint32_t>(getLE(body + length, 4));
    throwInputErrorUnless(crc == crc32(body, length),
                          where + ": CRC mismatch (the record was modified)");
    at += 8 + std::size_t{length} + 4;
    BodyReader r(body, length, where);
    if (magic == kTrailerMagic) {
      const std::uint64_t count = r.get(8);
      throwInputErrorUnless(r.done(), where + ": malformed trailer");
      throwInputErrorUnless(count == rec.samples.size(),
                            where + ": the trailer counts " + std::to_string(count) +
                                " records but " + std::to_string(rec.samples.size()) +
                                " were read (records removed?)");
      throwInputErrorUnless(at == data.size(), where + ": bytes after the trailer");
      trailer = true;
      break;
    }
    RecordedSample s;
    const auto name = [&](const char* field) {
      const std::uint64_t len = r.get(2);
      throwInputErrorUnless(len <= kMaxNameBytes, [&] {
        return where + ": " + field + " name of " + std::to_string(len) +
               " bytes exceeds the limit of " + std::to_string(kMaxNameBytes) +
               " (cairn::limits::kMaxNameBytes)";
      });
      return r.string(len);
    };
    s.topic = name("topic");
    s.type_name = name("type");
    s.receive_time_ns = static_cast<std::int64_t>(r.get(8));
    s.source_time_ns = static_cast<std::int64_t>(r.get(8));
    r.bytes(s.writer.data(), s.writer.size());
    const std::uint64_t n = r.get(4);
    throwInputErrorUnless(n == r.left(), [&] {  // before allocating: a forged length
      return where + ": payload length " + std::to_string(n) + " but " +
             std::to_string(r.left()) + " bytes are left in the record";
    });
    s.payload.resize(n);
    r.bytes(s.payload.data(), n);
    throwInputErrorUnless(r.done(), where + ": bytes left over in the record");
    rec.samples.push_back(std::move(s));
  }
  throwInputErrorUnless(trailer, what + ": truncated (no trailer after " +
                                     std::to_string(rec.samples.size()) +
                                     " records; the recorder did not finish)");
  return rec;
}

}  // namespace cairn::recording
