// The recording reader checks a record's own lengths before allocating: a payload length forged
// to 4 GiB (with a matching CRC) and names beyond the 4096-byte limit are refused, naming the
// record; a directory is refused as a recording.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "cairn/core/error.h"
#include "cairn/recording/recording_file.h"

namespace cairn::recording {
namespace {

namespace fs = std::filesystem;

void putLE(std::vector<std::uint8_t>* b, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) b->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

std::vector<std::uint8_t> framed(std::uint32_t magic, const std::vector<std::uint8_t>& body) {
  std::vector<std::uint8_t> r;
  putLE(&r, magic, 4);
  putLE(&r, body.size(), 4);
  r.insert(r.end(), body.begin(), body.end());
  putLE(&r, crc32(body.data(), body.size()), 4);
  return r;
}

class RecordingLimitsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cairn_recording_limits_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    // The header line of a real (empty) recording.
    const std::string empty = (dir_ / "empty.rec").string();
    { RecordingWriter w(empty, RecordingHeader{}); }
    std::ifstream in(empty, std::ios::binary);
    std::string line;
    std::getline(in, line);
    header_.assign(line.begin(), line.end());
    header_.push_back('\n');
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// A recording of one record with this body (CRCs and the trailer's count correct).
  std::string withRecord(const std::vector<std::uint8_t>& body) const {
    std::vector<std::uint8_t> file = header_;
    const auto rec = framed(0x31535243u, body);  // "CRS1"
    file.insert(file.end(), rec.begin(), rec.end());
    std::vector<std::uint8_t> count;
    putLE(&count, 1, 8);
    const auto trailer = framed(0x31455243u, count);  // "CRE1"
    file.insert(file.end(), trailer.begin(), trailer.end());
    const std::string p = (dir_ / "forged.rec").string();
    std::ofstream(p, std::ios::binary)
        .write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
    return p;
  }
  static std::vector<std::uint8_t> body(std::size_t topic_bytes, std::uint64_t payload_length,
                                        std::size_t payload_bytes) {
    std::vector<std::uint8_t> b;
    putLE(&b, topic_bytes, 2);
    b.insert(b.end(), topic_bytes, 't');
    putLE(&b, 4, 2);
    b.insert(b.end(), {'T', 'y', 'p', 'e'});
    putLE(&b, 1, 8);                 // receive time
    putLE(&b, 2, 8);                 // source time
    b.insert(b.end(), 16, 0);        // writer GUID
    putLE(&b, payload_length, 4);
    b.insert(b.end(), payload_bytes, 0xAB);
    return b;
  }
  static std::string errorOf(const std::string& p) {
    try {
      readRecording(p);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
  std::vector<std::uint8_t> header_;
};

TEST_F(RecordingLimitsTest, ReadsAWellFormedRecord) {
  const Recording r = readRecording(withRecord(body(5, 3, 3)));
  ASSERT_EQ(r.samples.size(), 1u);
  EXPECT_EQ(r.samples[0].topic, "ttttt");
  EXPECT_EQ(r.samples[0].payload.size(), 3u);
}

TEST_F(RecordingLimitsTest, ForgedPayloadLengthIsRefusedBeforeAllocating) {
  // Before: the reader zero-filled 4 GiB for this record before noticing it is 3 bytes long.
  const std::string e = errorOf(withRecord(body(5, 0xFFFFFFFFu, 3)));
  EXPECT_NE(e.find("record 0 at byte"), std::string::npos) << e;
  EXPECT_NE(e.find("payload length 4294967295 but 3 bytes are left in the record"),
            std::string::npos)
      << e;
}

TEST_F(RecordingLimitsTest, NamesLongerThanTheLimitAreRefused) {
  EXPECT_EQ(readRecording(withRecord(body(4096, 0, 0))).samples.at(0).topic.size(), 4096u);
  const std::string e = errorOf(withRecord(body(4097, 0, 0)));
  EXPECT_NE(e.find("topic name of 4097 bytes exceeds the limit of 4096"), std::string::npos) << e;
}

TEST_F(RecordingLimitsTest, DirectoryIsNotARecording) {
  EXPECT_NE(errorOf(dir_.string()).find("is a directory"), std::string::npos);
}

}  // namespace
}  // namespace cairn::recording
