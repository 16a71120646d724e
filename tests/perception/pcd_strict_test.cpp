// The PCD reader holds binary bodies to their header exactly, as it holds ASCII ones: a body
// longer than POINTS records (a shifted field, a wrong SIZE) is refused and named as misaligned,
// a binary_compressed body may carry padding after its stream (as PCL writes); and writePcd replaces
// an existing file only once the new one is complete.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "cairn/core/error.h"
#include "cairn/perception/pcd_io.h"

namespace cairn::perception {
namespace {

namespace fs = std::filesystem;

class PcdStrictTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cairn_pcd_strict_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p;
  }
  static std::string errorOf(const std::string& file) {
    try {
      readPcd(file);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  static std::string header(const std::string& data, int points) {
    return "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
           std::to_string(points) + "\nHEIGHT 1\nPOINTS " + std::to_string(points) + "\nDATA " +
           data + "\n";
  }
  static std::string records(int n) {
    std::string s;
    for (int i = 0; i < n; ++i) {
      const float xyz[3] = {0.1f * i, 0.2f, 1.0f};
      s.append(reinterpret_cast<const char*>(xyz), 12);
    }
    return s;
  }

  fs::path dir_;
};

TEST_F(PcdStrictTest, BinaryBodyMustMatchTheHeaderExactly) {
  const std::string exact = write("exact.pcd", header("binary", 3) + records(3));
  EXPECT_EQ(readPcd(exact).points.size(), 3u);

  // One whole record too many: before, the extra record was silently ignored.
  const std::string e1 = errorOf(write("extra.pcd", header("binary", 3) + records(4)));
  EXPECT_NE(e1.find("misaligned or oversized binary data"), std::string::npos) << e1;
  EXPECT_NE(e1.find("the body has 48 (4 records)"), std::string::npos) << e1;

  // A shifted layout: one stray byte, not a whole record.
  const std::string e2 = errorOf(write("shifted.pcd", header("binary", 3) + "\x01" + records(3)));
  EXPECT_NE(e2.find("37 (3 records and 1 bytes: not a whole record)"), std::string::npos) << e2;

  // Short bodies stay "truncated".
  const std::string e3 = errorOf(write("short.pcd", header("binary", 3) + records(2)));
  EXPECT_NE(e3.find("truncated binary data"), std::string::npos) << e3;
}

// Unlike a binary body, a compressed one says itself where its data ends (its two size fields):
// bytes after the stream are padding. PCL writes such padding (every mOSD scene has 3888-3889
// bytes of it), so it is accepted and the cloud is the same.
TEST_F(PcdStrictTest, CompressedBodyMayBePaddedAfterItsStream) {
  PointCloud cloud;
  cloud.width = 5;
  cloud.height = 1;
  for (int i = 0; i < 5; ++i) cloud.points.emplace_back(0.1f * i, 0.0f, 1.0f);
  const std::string good = (dir_ / "good.pcd").string();
  writePcd(good, cloud, PcdEncoding::kBinaryCompressed);
  EXPECT_EQ(readPcd(good).points.size(), 5u);
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const PointCloud padded = readPcd(write("padded.pcd", bytes + std::string(3889, '\0')));
  ASSERT_EQ(padded.points.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(padded.points[i], cloud.points[i]) << i;
  // A stream cut short is still refused.
  const std::string e = errorOf(write("cut.pcd", bytes.substr(0, bytes.size() - 1)));
  EXPECT_NE(e.find("truncated binary_compressed data"), std::string::npos) << e;
}

TEST_F(PcdStrictTest, WriterLeavesTheOldFileWhenItFails) {
  const std::string target = write("keep.pcd", "old content");
  PointCloud bad;  // width * height != points: refused before anything is written
  bad.width = 2;
  bad.height = 1;
  bad.points.emplace_back(0.f, 0.f, 1.f);
  EXPECT_THROW(writePcd(target, bad, PcdEncoding::kBinary), InputError);
  std::ifstream in(target, std::ios::binary);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()),
            "old content");
  EXPECT_THROW(writePcd(dir_.string(), bad, PcdEncoding::kBinary), InputError);  // a directory
}

}  // namespace
}  // namespace cairn::perception
