// Tests of the PCD reader/writer: round trips, PCL compatibility (PCL only here), older headers,
// every malformed-file error, hostile-input fuzzing, and the mOSD scenes.
#include "cairn/perception/pcd_io.h"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "cairn/core/error.h"

namespace cairn::perception {
namespace {

namespace fs = std::filesystem;

class PcdIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cairn_pcd_io_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::string writeFile(const std::string& name, const std::string& bytes) const {
    const std::string p = path(name);
    std::ofstream out(p, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p;
  }

  static std::string readFile(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  // Expects readPcd(file) to throw InputError whose message starts with the path and contains
  // `needle`.
  static void expectReadError(const std::string& file, const std::string& needle) {
    try {
      readPcd(file);
      ADD_FAILURE() << file << ": no error, expected one containing '" << needle << "'";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(file + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(needle), std::string::npos)
          << "message '" << message << "' lacks '" << needle << "'";
    }
  }

  fs::path dir_;
};

// An organized 4x3 cloud with NaN holes, colours and labels.
PointCloud sampleCloud() {
  PointCloud c;
  c.width = 4;
  c.height = 3;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-2.f, 2.f);
  for (int i = 0; i < 12; ++i) {
    if (i == 5 || i == 9) {
      const float nan = std::numeric_limits<float>::quiet_NaN();
      c.points.emplace_back(nan, nan, nan);
    } else {
      c.points.emplace_back(u(rng), u(rng), 0.5f + std::abs(u(rng)));
    }
    c.colors.push_back((static_cast<std::uint32_t>(rng()) & 0xFFFFFFu));
    c.labels.push_back(static_cast<std::uint32_t>(i * 7));
  }
  c.points[0] = Eigen::Vector3f(1e-30f, -3.4e38f, 0.1f);  // extreme but finite values
  c.colors[1] = 0xFFFFFF;                                 // opaque white: a NaN float pattern
  c.labels[2] = 4294967295u;
  return c;
}

void expectSameCloud(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(a.points[i][k])) {
        EXPECT_TRUE(std::isnan(b.points[i][k])) << i;
      } else {
        EXPECT_EQ(a.points[i][k], b.points[i][k]) << "point " << i << " coordinate " << k;
      }
    }
  }
  EXPECT_EQ(a.colors, b.colors);
  EXPECT_EQ(a.labels, b.labels);
}

TEST_F(PcdIoTest, RoundTripAllEncodings) {
  const PointCloud cloud = sampleCloud();
  for (PcdEncoding e :
       {PcdEncoding::kAscii, PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed}) {
    SCOPED_TRACE(toString(e));
    const std::string file = path(std::string("cloud_") + toString(e) + ".pcd");
    writePcd(file, cloud, e);
    const PointCloud back = readPcd(file);
    EXPECT_TRUE(back.isOrganized());
    expectSameCloud(cloud, back);
  }
}

TEST_F(PcdIoTest, RoundTripLargeUnorganizedCompressed) {
  PointCloud cloud;
  std::mt19937 rng(3);
  std::normal_distribution<float> g(0.f, 1.f);
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    // Quantized like a depth camera, so the data compresses.
    cloud.points.emplace_back(std::round(g(rng) * 500) / 500, std::round(g(rng) * 500) / 500,
                              1.f + std::round(std::abs(g(rng)) * 500) / 500);
    cloud.colors.push_back(0x102030u * static_cast<std::uint32_t>(i % 5));
    cloud.labels.push_back(static_cast<std::uint32_t>(i / 1000));
  }
  cloud.width = n;
  cloud.height = 1;
  const std::string file = path("large.pcd");
  writePcd(file, cloud, PcdEncoding::kBinaryCompressed);
  EXPECT_LT(fs::file_size(file), static_cast<std::uintmax_t>(n) * 20);  // it did compress
  const PointCloud back = readPcd(file);
  EXPECT_FALSE(back.isOrganized());
  expectSameCloud(cloud, back);
}

TEST_F(PcdIoTest, WriterWithoutColorsAndLabelsWritesZeros) {
  PointCloud cloud;
  cloud.points = {{0, 0, 1}, {1, 0, 1}};
  cloud.width = 2;
  const std::string file = path("plain.pcd");
  writePcd(file, cloud, PcdEncoding::kBinary);
  const PointCloud back = readPcd(file);
  EXPECT_EQ(back.colors, std::vector<std::uint32_t>(2, 0));
  EXPECT_EQ(back.labels, std::vector<std::uint32_t>(2, 0));
}

TEST_F(PcdIoTest, WriterRejectsInconsistentClouds) {
  PointCloud cloud;
  cloud.points = {{0, 0, 1}, {1, 0, 1}};
  cloud.width = 3;
  EXPECT_THROW(writePcd(path("a.pcd"), cloud, PcdEncoding::kAscii), InputError);
  cloud.width = 2;
  cloud.labels = {1};
  EXPECT_THROW(writePcd(path("b.pcd"), cloud, PcdEncoding::kAscii), InputError);
  cloud.labels.clear();
  cloud.colors = {1, 2, 3};
  EXPECT_THROW(writePcd(path("c.pcd"), cloud, PcdEncoding::kAscii), InputError);
  cloud.colors.clear();
  EXPECT_THROW(writePcd((dir_ / "no_such_dir" / "d.pcd").string(), cloud, PcdEncoding::kAscii),
               InputError);
}

TEST(Lzf, RoundTripsRandomAndRepetitiveData) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const std::size_t size = static_cast<std::size_t>(rng() % 20000);
    std::vector<std::uint8_t> data(size);
    const int alphabet = 1 + trial % 7 == 1 ? 256 : 1 + trial % 7;
    for (auto& b : data) b = static_cast<std::uint8_t>(rng() % alphabet);
    if (trial % 5 == 0) std::fill(data.begin(), data.end(), 42);  // long runs (overlapping refs)
    const auto packed = lzfCompress(data.data(), data.size());
    const auto back = lzfDecompress(packed.data(), packed.size(), data.size());
    EXPECT_EQ(back, data) << "trial " << trial;
  }
}

TEST(Lzf, RoundTripsPeriodicDataOfEveryShortPeriod) {
  // Back references at distances 1..16 (repeated NaNs in a column are distance 4), with long
  // and short matches and a random tail, so every copy path of the decompressor runs, also
  // within 8 bytes of the end of the output.
  std::mt19937 rng(3);
  for (std::size_t period = 1; period <= 16; ++period) {
    for (std::size_t size : {std::size_t{5}, std::size_t{17}, std::size_t{300}, std::size_t{4099}}) {
      std::vector<std::uint8_t> data(size);
      for (std::size_t i = 0; i < size; ++i) {
        data[i] = i < period ? static_cast<std::uint8_t>(rng()) : data[i - period];
      }
      for (std::size_t i = size - std::min<std::size_t>(size, 3); i < size; ++i) {
        data[i] = static_cast<std::uint8_t>(rng());
      }
      const auto packed = lzfCompress(data.data(), data.size());
      EXPECT_EQ(lzfDecompress(packed.data(), packed.size(), data.size()), data)
          << "period " << period << ", size " << size;
    }
  }
}

TEST(Lzf, RejectsMalformedStreamsWithoutCrashing) {
  // A back reference before the start of the output.
  const std::vector<std::uint8_t> back_ref = {0x20, 0x05};
  EXPECT_THROW(lzfDecompress(back_ref.data(), back_ref.size(), 10), InputError);
  // A literal run longer than the input.
  const std::vector<std::uint8_t> literal = {0x1F, 'a', 'b'};
  EXPECT_THROW(lzfDecompress(literal.data(), literal.size(), 32), InputError);
  // Output larger than expected.
  const std::vector<std::uint8_t> big = {0x02, 'a', 'b', 'c'};
  EXPECT_THROW(lzfDecompress(big.data(), big.size(), 2), InputError);
  // Output smaller than expected.
  EXPECT_THROW(lzfDecompress(big.data(), big.size(), 4), InputError);
  // Random streams: an error or exactly the expected size, never a crash.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<std::uint8_t> junk(1 + rng() % 200);
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    try {
      EXPECT_EQ(lzfDecompress(junk.data(), junk.size(), 300).size(), 300u);
    } catch (const InputError&) {
    }
  }
}

// ---- PCL compatibility ------------------------------------------------------------------------

pcl::PointCloud<pcl::PointXYZRGBL> toPcl(const PointCloud& c) {
  pcl::PointCloud<pcl::PointXYZRGBL> p;
  p.width = c.width;
  p.height = c.height;
  p.is_dense = false;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    pcl::PointXYZRGBL q;
    q.x = c.points[i].x();
    q.y = c.points[i].y();
    q.z = c.points[i].z();
    q.rgba = 0xFF000000u | c.colors[i];
    q.label = c.labels[i];
    p.push_back(q);
  }
  p.width = c.width;
  p.height = c.height;
  return p;
}

TEST_F(PcdIoTest, ReadsFilesWrittenByPcl) {
  const PointCloud cloud = sampleCloud();
  const pcl::PointCloud<pcl::PointXYZRGBL> pcl_cloud = toPcl(cloud);
  const struct {
    const char* name;
    int mode;  // 0 ascii, 1 binary, 2 binary_compressed
  } cases[] = {{"ascii", 0}, {"binary", 1}, {"compressed", 2}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string file = path(std::string("pcl_") + c.name + ".pcd");
    pcl::PCDWriter writer;
    int rc = 0;
    if (c.mode == 0) rc = writer.writeASCII(file, pcl_cloud, 9);
    if (c.mode == 1) rc = writer.writeBinary(file, pcl_cloud);
    if (c.mode == 2) rc = writer.writeBinaryCompressed(file, pcl_cloud);
    ASSERT_EQ(rc, 0);
    expectSameCloud(cloud, readPcd(file));
  }
  // The convenience API too.
  const std::string file = path("pcl_save.pcd");
  ASSERT_EQ(pcl::io::savePCDFile(file, pcl_cloud, true), 0);
  expectSameCloud(cloud, readPcd(file));
}

TEST_F(PcdIoTest, PclReadsOurFiles) {
  const PointCloud cloud = sampleCloud();
  for (PcdEncoding e :
       {PcdEncoding::kAscii, PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed}) {
    SCOPED_TRACE(toString(e));
    const std::string file = path(std::string("ours_") + toString(e) + ".pcd");
    writePcd(file, cloud, e);
    pcl::PointCloud<pcl::PointXYZRGBL> p;
    ASSERT_EQ(pcl::io::loadPCDFile(file, p), 0);
    ASSERT_EQ(p.size(), cloud.points.size());
    EXPECT_EQ(p.width, cloud.width);
    EXPECT_EQ(p.height, cloud.height);
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (std::isnan(cloud.points[i].x())) {
        EXPECT_TRUE(std::isnan(p[i].x));
        continue;
      }
      EXPECT_EQ(p[i].x, cloud.points[i].x());
      EXPECT_EQ(p[i].y, cloud.points[i].y());
      EXPECT_EQ(p[i].z, cloud.points[i].z());
      EXPECT_EQ(p[i].rgba & 0xFFFFFFu, cloud.colors[i]) << i;
      EXPECT_EQ(p[i].label, cloud.labels[i]);
    }
  }
}

// ---- Header variants ----------------------------------------------------------------------------

TEST_F(PcdIoTest, ReadsOlderHeadersAndDefaults) {
  // 0.5/0.6 style: COLUMNS, no SIZE/TYPE/COUNT (float), only POINTS, CRLF line ends.
  const std::string file = writeFile(
      "old.pcd",
      "# old file\r\nVERSION .5\r\nCOLUMNS x y z\r\nPOINTS 2\r\nDATA ascii\r\n1 2 3\r\n4 5 6\r\n");
  const PointCloud c = readPcd(file);
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.width, 2u);
  EXPECT_EQ(c.height, 1u);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_TRUE(c.colors.empty());
  EXPECT_TRUE(c.labels.empty());
  // WIDTH without HEIGHT or POINTS; last line without newline.
  const PointCloud d =
      readPcd(writeFile("width_only.pcd",
                        "VERSION .6\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nDATA ascii\n"
                        "+1.5 -2e0 nan\n1 2 3"));
  ASSERT_EQ(d.points.size(), 2u);
  EXPECT_EQ(d.points[0].x(), 1.5f);
  EXPECT_TRUE(std::isnan(d.points[0].z()));
}

TEST_F(PcdIoTest, ReadsLabelTypesColorsAndSkipsOtherFields) {
  // Binary: label U2, float-packed rgb, a double z, padding and a 33-element descriptor.
  std::string body;
  auto put = [&](const auto& v) { body.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
  const std::string header =
      "VERSION 0.7\nFIELDS _ x y z normal_x fpfh rgb label\nSIZE 1 4 4 8 4 4 4 2\n"
      "TYPE U F F F F F F U\nCOUNT 3 1 1 1 1 33 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n"
      "DATA binary\n";
  for (int i = 0; i < 2; ++i) {
    body.append(3, '\x7f');
    put(1.0f + i);
    put(2.0f);
    put(3.0 + i);
    put(0.5f);
    for (int k = 0; k < 33; ++k) put(static_cast<float>(k));
    const std::uint32_t rgb_bits = 0x00A0B0C0u + static_cast<std::uint32_t>(i);
    float rgb;
    std::memcpy(&rgb, &rgb_bits, 4);
    put(rgb);
    put(static_cast<std::uint16_t>(65535 - i));
  }
  const PointCloud c = readPcd(writeFile("fields.pcd", header + body));
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(2, 2, 4));
  EXPECT_EQ(c.colors, (std::vector<std::uint32_t>{0xA0B0C0u, 0xA0B0C1u}));
  EXPECT_EQ(c.labels, (std::vector<std::uint32_t>{65535, 65534}));

  // ASCII: signed label, rgba as unsigned with alpha, float rgb in float notation.
  const PointCloud a = readPcd(writeFile(
      "ascii_types.pcd",
      "FIELDS x y z rgba label\nSIZE 4 4 4 4 4\nTYPE F F F U I\nCOUNT 1 1 1 1 1\nWIDTH 2\n"
      "HEIGHT 1\nPOINTS 2\nDATA ascii\n0 0 1 4278190335 7\n0 0 2 16711680 3.0\n"));
  EXPECT_EQ(a.colors, (std::vector<std::uint32_t>{0x0000FFu, 0xFF0000u}));
  EXPECT_EQ(a.labels, (std::vector<std::uint32_t>{7, 3}));
  const std::uint32_t bits = 0x00FF8000u;
  float f;
  std::memcpy(&f, &bits, 4);
  char text[64];
  std::snprintf(text, sizeof(text), "%.9g", static_cast<double>(f));
  const PointCloud r = readPcd(writeFile(
      "ascii_rgb_float.pcd", std::string("FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 1\n"
                                         "POINTS 1\nDATA ascii\n0 0 1 ") +
                                 text + "\n"));
  EXPECT_EQ(r.colors, (std::vector<std::uint32_t>{0xFF8000u}));
}

// ---- Malformed files ----------------------------------------------------------------------------

std::string xyzHeader(const std::string& data, std::uint64_t width, std::uint64_t height = 1,
                      std::uint64_t points = 0) {
  if (points == 0) points = width * height;
  return "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
         std::to_string(width) + "\nHEIGHT " + std::to_string(height) +
         "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points) + "\nDATA " + data + "\n";
}

TEST_F(PcdIoTest, MissingFileAndDirectory) {
  expectReadError(path("absent.pcd"), "no such file");
  expectReadError(dir_.string(), "directory");
}

TEST_F(PcdIoTest, BadHeaders) {
  const struct {
    const char* name;
    std::string content;
    const char* needle;
  } cases[] = {
      {"empty", "", "empty file"},
      {"garbage", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16) + std::string(100, '\xff'),
       "garbage"},
      {"text", "hello world\n", "unknown header keyword"},
      {"no_data", "VERSION 0.7\nFIELDS x y z\nWIDTH 1\nPOINTS 1\n", "without a DATA line"},
      {"no_fields", "VERSION 0.7\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n", "missing FIELDS"},
      {"bad_version", "VERSION 2.0\nFIELDS x y z\nWIDTH 1\nDATA ascii\n1 2 3\n",
       "unsupported VERSION"},
      {"twice", "FIELDS x y z\nFIELDS x y z\nWIDTH 1\nDATA ascii\n1 2 3\n", "appears twice"},
      {"size_count", "FIELDS x y z\nSIZE 4 4\nWIDTH 1\nDATA ascii\n1 2 3\n", "SIZE has 2"},
      {"bad_size", "FIELDS x y z\nSIZE 4 4 3\nWIDTH 1\nDATA ascii\n1 2 3\n", "SIZE"},
      {"float2", "FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
       "needs SIZE 4 or 8"},
      {"bad_type", "FIELDS x y z\nTYPE F F Q\nWIDTH 1\nDATA ascii\n1 2 3\n", "TYPE"},
      {"count0", "FIELDS x y z\nCOUNT 1 1 0\nWIDTH 1\nDATA ascii\n1 2 3\n", "COUNT"},
      {"bad_width", "FIELDS x y z\nWIDTH -3\nDATA ascii\n1 2 3\n", "not a count"},
      {"no_width", "FIELDS x y z\nDATA ascii\n1 2 3\n", "missing WIDTH and POINTS"},
      {"bad_viewpoint", "FIELDS x y z\nWIDTH 1\nVIEWPOINT 0 0 0 1 0 0\nDATA ascii\n1 2 3\n",
       "VIEWPOINT"},
      {"bad_data", "FIELDS x y z\nWIDTH 1\nDATA zipped\n1 2 3\n", "unknown DATA encoding"},
      {"wrong_points", xyzHeader("ascii", 2, 2, 5) + "1 2 3\n", "POINTS 5 != WIDTH*HEIGHT"},
      {"zero_points", xyzHeader("ascii", 0, 1, 0), "no points"},
      {"missing_x", "FIELDS a y z\nWIDTH 1\nDATA ascii\n1 2 3\n", "no x field"},
      {"missing_z", "FIELDS x y\nWIDTH 1\nDATA ascii\n1 2\n", "no z field"},
      {"x_count", "FIELDS x y z\nCOUNT 2 1 1\nWIDTH 1\nDATA ascii\n1 1 2 3\n", "COUNT 1"},
      {"two_colors", "FIELDS x y z rgb rgba\nWIDTH 1\nDATA ascii\n1 2 3 4 5\n", "rgb/rgba"},
      {"huge", xyzHeader("binary", 100000, 100000) + "tiny", "exceeds the limit"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    expectReadError(writeFile(std::string(c.name) + ".pcd", c.content), c.needle);
  }
}

TEST_F(PcdIoTest, BadBodies) {
  const auto sizes = [](std::uint32_t compressed, std::uint32_t uncompressed) {
    std::string s(8, '\0');
    std::memcpy(&s[0], &compressed, 4);
    std::memcpy(&s[4], &uncompressed, 4);
    return s;
  };
  std::string one_point(12, '\0');
  const float xyz[3] = {1, 2, 3};
  std::memcpy(one_point.data(), xyz, 12);
  const struct {
    const char* name;
    std::string content;
    const char* needle;
  } cases[] = {
      // A header promising 49 million points over a 12-byte body: rejected before allocating.
      {"huge_binary", xyzHeader("binary", 7000, 7000) + one_point, "truncated binary"},
      {"huge_ascii", xyzHeader("ascii", 7000, 7000) + "1 2 3\n", "too short"},
      {"huge_compressed", xyzHeader("binary_compressed", 7000, 7000) + sizes(4, 588000000) + "abcd",
       "impossible"},
      {"compressed_zero", xyzHeader("binary_compressed", 1) + sizes(0, 12), "impossible"},
      {"truncated_binary", xyzHeader("binary", 2) + one_point + "abc", "truncated binary"},
      {"ascii_few_lines", xyzHeader("ascii", 3) + "1.25 2.25 3.25\n4.25 5.25 6.25\n", "truncated"},
      {"ascii_many_lines", xyzHeader("ascii", 1) + "1 2 3\n4 5 6\n", "more data lines"},
      {"ascii_tokens", xyzHeader("ascii", 2) + "1 2 3\n44 55\n", "2 values, expected 3"},
      {"ascii_value", xyzHeader("ascii", 1) + "1 2 x3\n", "bad value"},
      {"all_nan", xyzHeader("ascii", 2) + "nan nan nan\n1 nan 2\n", "no finite point"},
      {"negative_label", "FIELDS x y z label\nTYPE F F F I\nWIDTH 1\nDATA ascii\n1 2 3 -1\n",
       "label"},
      {"fraction_label", "FIELDS x y z label\nTYPE F F F F\nWIDTH 1\nDATA ascii\n1 2 3 1.5\n",
       "label"},
      {"label_range",
       "FIELDS x y z label\nSIZE 4 4 4 1\nTYPE F F F U\nWIDTH 1\nDATA ascii\n1 2 3 256\n",
       "bad value"},
      {"compressed_no_sizes", xyzHeader("binary_compressed", 1) + "ab", "no size fields"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    expectReadError(writeFile(std::string(c.name) + ".pcd", c.content), c.needle);
  }
}

TEST_F(PcdIoTest, CorruptCompressedFiles) {
  PointCloud cloud = sampleCloud();
  const std::string good_file = path("good.pcd");
  writePcd(good_file, cloud, PcdEncoding::kBinaryCompressed);
  const std::string good = readFile(good_file);
  const std::size_t body = good.find("DATA binary_compressed\n") + 23;
  ASSERT_LT(body + 8, good.size());

  // Truncated: the compressed size no longer fits the file.
  expectReadError(writeFile("cut.pcd", good.substr(0, good.size() - 5)), "truncated");
  // Compressed size larger than the file.
  std::string bigger = good;
  const std::uint32_t huge = 1u << 30;
  std::memcpy(&bigger[body], &huge, 4);
  expectReadError(writeFile("bigger.pcd", bigger), "truncated");
  // Uncompressed size that disagrees with the header.
  std::string wrong = good;
  std::uint32_t uncompressed;
  std::memcpy(&uncompressed, &wrong[body + 4], 4);
  ++uncompressed;
  std::memcpy(&wrong[body + 4], &uncompressed, 4);
  expectReadError(writeFile("wrong.pcd", wrong), "uncompressed size");
  // Compressed size too small: the stream decompresses to the wrong size.
  std::string shorter = good;
  std::uint32_t compressed;
  std::memcpy(&compressed, &shorter[body], 4);
  compressed -= 3;
  std::memcpy(&shorter[body], &compressed, 4);
  expectReadError(writeFile("shorter.pcd", shorter), "corrupt binary_compressed");
}

// Every truncation and many byte flips of valid files: an InputError or a cloud, never a crash.
TEST_F(PcdIoTest, FuzzedFilesNeverCrash) {
  const PointCloud cloud = sampleCloud();
  std::mt19937 rng(1);
  for (PcdEncoding e :
       {PcdEncoding::kAscii, PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed}) {
    const std::string good_file = path("fuzz_src.pcd");
    writePcd(good_file, cloud, e);
    const std::string good = readFile(good_file);
    int errors = 0;
    for (std::size_t cut = 0; cut < good.size(); ++cut) {
      try {
        readPcd(writeFile("fuzz.pcd", good.substr(0, cut)));
      } catch (const InputError&) {
        ++errors;
      }
    }
    for (int trial = 0; trial < 400; ++trial) {
      std::string bad = good;
      for (int k = 0; k < 1 + trial % 4; ++k) {
        bad[rng() % bad.size()] = static_cast<char>(rng());
      }
      try {
        const PointCloud c = readPcd(writeFile("fuzz.pcd", bad));
        EXPECT_EQ(c.points.size(), static_cast<std::size_t>(c.width) * c.height);
      } catch (const InputError&) {
        ++errors;
      }
    }
    EXPECT_GT(errors, 0);
  }
}

// ---- The mOSD dataset
// ----------------------------------------------------------------------------

TEST(PcdIoMosd, EverySceneParses) {
  const fs::path root = fs::path(CAIRN_SHARED_DIR) / "datasets" / "mosd";
  if (!fs::exists(root)) GTEST_SKIP() << "mOSD dataset not found at " << root;
  int scenes = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".pcd") continue;
    SCOPED_TRACE(entry.path().string());
    const PointCloud c = readPcd(entry.path().string());
    ++scenes;
    EXPECT_EQ(c.points.size(), static_cast<std::size_t>(c.width) * c.height);
    EXPECT_EQ(c.labels.size(), c.points.size());
    EXPECT_EQ(c.colors.size(), c.points.size());
    const std::string name = entry.path().stem().string();
    const bool unorganized = name == "test43" || name == "test56" || name == "test58";
    EXPECT_EQ(c.isOrganized(), !unorganized);
    if (c.isOrganized()) {
      EXPECT_EQ(c.width, 640u);
      EXPECT_EQ(c.height, 480u);
    }
    std::size_t finite = 0;
    for (const auto& p : c.points) finite += p.allFinite();
    EXPECT_GT(finite, 50000u);
  }
  EXPECT_EQ(scenes, 62);
}

}  // namespace
}  // namespace cairn::perception
