#include "cairn/perception/pcd_io.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string_view>
#include <system_error>

#include "cairn/core/error.h"
#include "cairn/core/output_file.h"
#include "lzf.h"
#include "pcd_header.h"
#include "pcd_tokens.h"

namespace cairn::perception {
namespace {

using pcd::DataKind;
using pcd::fail;
using pcd::Field;
using pcd::Header;
using pcd::parseDouble;
using pcd::parseFloat;
using pcd::parseSigned;
using pcd::parseUnsigned;
using pcd::quoted;
using pcd::splitTokens;

// Binary data is read in chunks of this many points so the raw body is never held in full.
constexpr std::uint64_t kChunkPoints = 1 << 16;


// ---------------------------------------------------------------------------------------------
// Values

template <typename T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

double loadNumber(const std::uint8_t* p, const Field& f) {
  switch (f.type) {
    case 'F':
      return f.size == 4 ? load<float>(p) : load<double>(p);
    case 'I':
      switch (f.size) {
        case 1:
          return load<std::int8_t>(p);
        case 2:
          return load<std::int16_t>(p);
        case 4:
          return load<std::int32_t>(p);
        default:
          return static_cast<double>(load<std::int64_t>(p));
      }
    default:
      switch (f.size) {
        case 1:
          return load<std::uint8_t>(p);
        case 2:
          return load<std::uint16_t>(p);
        case 4:
          return load<std::uint32_t>(p);
        default:
          return static_cast<double>(load<std::uint64_t>(p));
      }
  }
}

// A label as uint32, or nullopt when negative, fractional, non-finite or too large.
std::optional<std::uint32_t> loadLabel(const std::uint8_t* p, const Field& f) {
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint32_t>::max();
  if (f.type == 'U') {
    std::uint64_t v = 0;
    switch (f.size) {
      case 1:
        v = load<std::uint8_t>(p);
        break;
      case 2:
        v = load<std::uint16_t>(p);
        break;
      case 4:
        v = load<std::uint32_t>(p);
        break;
      default:
        v = load<std::uint64_t>(p);
        break;
    }
    if (v > kMax) return std::nullopt;
    return static_cast<std::uint32_t>(v);
  }
  if (f.type == 'I') {
    std::int64_t v = 0;
    switch (f.size) {
      case 1:
        v = load<std::int8_t>(p);
        break;
      case 2:
        v = load<std::int16_t>(p);
        break;
      case 4:
        v = load<std::int32_t>(p);
        break;
      default:
        v = load<std::int64_t>(p);
        break;
    }
    if (v < 0 || static_cast<std::uint64_t>(v) > kMax) return std::nullopt;
    return static_cast<std::uint32_t>(v);
  }
  const double v = loadNumber(p, f);
  if (!std::isfinite(v) || v < 0 || v > static_cast<double>(kMax) || v != std::floor(v)) {
    return std::nullopt;
  }
  return static_cast<std::uint32_t>(v);
}

// Writes one ASCII token as the field's binary representation. False if it does not parse.
bool encodeToken(std::string_view token, const Field& f, std::uint8_t* out) {
  if (f.type == 'F') {
    if (f.name == "rgb" || f.name == "rgba") {
      // Float-packed colour. PCL writes these as the integer of the bits; older writers wrote
      // the float's value. An integer token is taken as the bits.
      if (const auto u = parseUnsigned(token)) {
        if (*u > std::numeric_limits<std::uint32_t>::max()) return false;
        const auto bits = static_cast<std::uint32_t>(*u);
        std::memcpy(out, &bits, 4);
        return true;
      }
    }
    if (f.size == 4) {
      const auto v = parseFloat(token);
      if (!v) return false;
      std::memcpy(out, &*v, 4);
    } else {
      const auto v = parseDouble(token);
      if (!v) return false;
      std::memcpy(out, &*v, 8);
    }
    return true;
  }
  // Integers; integral values written in float notation ("3.0", "1e2") are accepted.
  std::optional<std::int64_t> s;
  std::optional<std::uint64_t> u;
  if (f.type == 'U') {
    u = parseUnsigned(token);
  } else {
    s = parseSigned(token);
  }
  if (!u && !s) {
    const auto d = parseDouble(token);
    if (!d || !std::isfinite(*d) || *d != std::floor(*d) || std::fabs(*d) > 9.2e18) return false;
    if (f.type == 'U') {
      if (*d < 0) return false;
      u = static_cast<std::uint64_t>(*d);
    } else {
      s = static_cast<std::int64_t>(*d);
    }
  }
  const int bits = 8 * f.size;
  if (f.type == 'U') {
    if (bits < 64 && *u >> bits) return false;
    const std::uint64_t v = *u;
    std::memcpy(out, &v, static_cast<std::size_t>(f.size));  // little-endian truncation
  } else {
    if (bits < 64) {
      const std::int64_t lo = -(std::int64_t{1} << (bits - 1));
      const std::int64_t hi = (std::int64_t{1} << (bits - 1)) - 1;
      if (*s < lo || *s > hi) return false;
    }
    const std::int64_t v = *s;
    std::memcpy(out, &v, static_cast<std::size_t>(f.size));
  }
  return true;
}

// Where the needed fields of consecutive points are: point i's field f is at base[f] + i*stride[f].
struct Locator {
  const std::uint8_t* base = nullptr;
  std::uint64_t stride = 0;
};

class CloudBuilder {
 public:
  CloudBuilder(const std::string& path, const Header& h) : path_(path), h_(h) {
    cloud_.width = static_cast<std::uint32_t>(h.width);
    cloud_.height = static_cast<std::uint32_t>(h.height);
    cloud_.points.reserve(h.points);
    if (h.color >= 0) cloud_.colors.reserve(h.points);
    if (h.label >= 0) cloud_.labels.reserve(h.points);
  }

  // Appends `n` points located by `loc` (indexed by field index; only needed fields are used).
  void append(const std::vector<Locator>& loc, std::uint64_t n) {
    const auto isF4 = [&](int f) { return h_.fields[f].type == 'F' && h_.fields[f].size == 4; };
    const bool float_xyz = isF4(h_.x) && isF4(h_.y) && isF4(h_.z);
    const bool u4_label =
        h_.label >= 0 && h_.fields[h_.label].type == 'U' && h_.fields[h_.label].size == 4;
    // The common layouts (float x y z, uint32 label) read their values directly; every other
    // layout converts through double.
    if (float_xyz && u4_label) {
      appendPoints<true, true>(loc, n);
    } else if (float_xyz) {
      appendPoints<true, false>(loc, n);
    } else {
      appendPoints<false, false>(loc, n);
    }
  }

  PointCloud finish() {
    if (cloud_.points.size() != h_.points) {
      fail(path_, "read " + std::to_string(cloud_.points.size()) + " points, header says " +
                      std::to_string(h_.points));
    }
    if (finite_ == 0) fail(path_, "no finite point: every point has a NaN or infinite coordinate");
    return std::move(cloud_);
  }

 private:
  template <bool kFloatXyz, bool kU4Label>
  void appendPoints(const std::vector<Locator>& loc, std::uint64_t n) {
    const Field& fx = h_.fields[h_.x];
    const Field& fy = h_.fields[h_.y];
    const Field& fz = h_.fields[h_.z];
    const auto coordinate = [](const std::uint8_t* p, const Field& f) {
      if constexpr (kFloatXyz) {
        return load<float>(p);
      } else {
        return static_cast<float>(loadNumber(p, f));
      }
    };
    // The arrays grow by n and are written in place (the fields' bases and strides hoisted).
    const std::size_t first = cloud_.points.size();
    cloud_.points.resize(first + n);
    Eigen::Vector3f* points = cloud_.points.data() + first;
    const std::uint8_t *x = loc[h_.x].base, *y = loc[h_.y].base, *z = loc[h_.z].base;
    const std::uint64_t sx = loc[h_.x].stride, sy = loc[h_.y].stride, sz = loc[h_.z].stride;
    std::uint64_t finite = 0;
    for (std::uint64_t i = 0; i < n; ++i) {
      const Eigen::Vector3f p(coordinate(x + i * sx, fx), coordinate(y + i * sy, fy),
                              coordinate(z + i * sz, fz));
      finite += p.allFinite();
      points[i] = p;
    }
    finite_ += finite;
    if (h_.color >= 0) {
      cloud_.colors.resize(first + n);
      std::uint32_t* colors = cloud_.colors.data() + first;
      const std::uint8_t* c = loc[h_.color].base;
      const std::uint64_t sc = loc[h_.color].stride;
      for (std::uint64_t i = 0; i < n; ++i) colors[i] = load<std::uint32_t>(c + i * sc) & 0xFFFFFFu;
    }
    if (h_.label >= 0) {
      cloud_.labels.resize(first + n);
      std::uint32_t* labels = cloud_.labels.data() + first;
      const std::uint8_t* l = loc[h_.label].base;
      const std::uint64_t sl = loc[h_.label].stride;
      const Field& fl = h_.fields[h_.label];
      for (std::uint64_t i = 0; i < n; ++i) {
        if constexpr (kU4Label) {
          labels[i] = load<std::uint32_t>(l + i * sl);
        } else {
          const auto label = loadLabel(l + i * sl, fl);
          if (!label) {
            fail(path_, "point " + std::to_string(first + i) +
                            ": label is negative, fractional or too large");
          }
          labels[i] = *label;
        }
      }
    }
  }

  const std::string& path_;
  const Header& h_;
  PointCloud cloud_;
  std::uint64_t finite_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Bodies

PointCloud readAscii(const std::string& path, std::ifstream& in, const Header& h,
                     std::uint64_t body_bytes) {
  // Each value takes at least one character and one separator.
  if (body_bytes + 1 < 2 * h.values_per_point * h.points) {
    fail(path, "ASCII body of " + std::to_string(body_bytes) + " bytes is too short for POINTS " +
                   std::to_string(h.points) + " with " + std::to_string(h.values_per_point) +
                   " values each");
  }
  CloudBuilder builder(path, h);
  std::vector<std::uint8_t> record(h.point_step);
  std::vector<Locator> loc(h.fields.size());
  for (std::size_t f = 0; f < h.fields.size(); ++f)
    loc[f] = {record.data() + h.fields[f].offset, 0};
  std::vector<char> needed(h.fields.size(), 0);
  for (int f : {h.x, h.y, h.z, h.color, h.label}) {
    if (f >= 0) needed[f] = 1;
  }
  std::string line;
  std::uint64_t read_points = 0;
  std::uint64_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const auto tokens = splitTokens(line);
    if (tokens.empty()) continue;
    if (read_points == h.points) {
      fail(path, "more data lines than POINTS " + std::to_string(h.points));
    }
    const std::string where = "data line " + std::to_string(line_number) + ": ";
    if (tokens.size() != h.values_per_point) {
      fail(path, where + std::to_string(tokens.size()) + " values, expected " +
                     std::to_string(h.values_per_point));
    }
    std::size_t t = 0;
    for (std::size_t f = 0; f < h.fields.size(); ++f) {
      const Field& field = h.fields[f];
      if (needed[f]) {
        if (!encodeToken(tokens[t], field, record.data() + field.offset)) {
          fail(path, where + "bad value " + quoted(tokens[t]) + " for field " + field.name);
        }
      }
      t += field.count;
    }
    builder.append(loc, 1);
    ++read_points;
  }
  if (read_points != h.points) {
    fail(path, "ASCII body has " + std::to_string(read_points) + " points, POINTS says " +
                   std::to_string(h.points) + " (truncated?)");
  }
  return builder.finish();
}

PointCloud readBinary(const std::string& path, std::ifstream& in, const Header& h,
                      std::uint64_t body_bytes) {
  // The body must be exactly POINTS records, as an ASCII body must be POINTS lines: a longer
  // one means the header's layout (SIZE, COUNT, FIELDS) does not describe the data.
  const std::uint64_t need = h.points * h.point_step;
  if (body_bytes != need) {
    const std::uint64_t whole = body_bytes / h.point_step;
    const std::uint64_t rest = body_bytes % h.point_step;
    fail(path, std::string(body_bytes < need ? "truncated" : "misaligned or oversized") +
                   " binary data: the header declares POINTS " + std::to_string(h.points) +
                   " x " + std::to_string(h.point_step) + "-byte records = " +
                   std::to_string(need) + " bytes, the body has " + std::to_string(body_bytes) +
                   " (" + std::to_string(whole) + " records" +
                   (rest ? " and " + std::to_string(rest) + " bytes: not a whole record" : "") +
                   ")");
  }
  CloudBuilder builder(path, h);
  const std::uint64_t chunk = std::min(h.points, kChunkPoints);
  std::vector<std::uint8_t> buffer(chunk * h.point_step);
  std::vector<Locator> loc(h.fields.size());
  for (std::uint64_t done = 0; done < h.points;) {
    const std::uint64_t n = std::min(chunk, h.points - done);
    const auto bytes = static_cast<std::streamsize>(n * h.point_step);
    in.read(reinterpret_cast<char*>(buffer.data()), bytes);
    if (in.gcount() != bytes) fail(path, "truncated binary data (read failed)");
    for (std::size_t f = 0; f < h.fields.size(); ++f) {
      loc[f] = {buffer.data() + h.fields[f].offset, h.point_step};
    }
    builder.append(loc, n);
    done += n;
  }
  return builder.finish();
}

PointCloud readBinaryCompressed(const std::string& path, std::ifstream& in, const Header& h,
                                std::uint64_t body_bytes) {
  if (body_bytes < 8) fail(path, "truncated binary_compressed data: no size fields");
  std::array<std::uint8_t, 8> sizes{};
  in.read(reinterpret_cast<char*>(sizes.data()), 8);
  if (in.gcount() != 8) fail(path, "cannot read the compressed sizes");
  const std::uint64_t compressed = load<std::uint32_t>(sizes.data());
  const std::uint64_t uncompressed = load<std::uint32_t>(sizes.data() + 4);
  const std::uint64_t expected = h.points * h.point_step;
  if (compressed > body_bytes - 8) {
    fail(path, "truncated binary_compressed data: compressed size " + std::to_string(compressed) +
                   " but only " + std::to_string(body_bytes - 8) + " bytes follow");
  }
  // Bytes after the compressed stream are padding, not data: its two sizes say where the data
  // ends and what it holds (PCL-written files carry them: every mOSD scene ends with 3888 or
  // 3889 bytes after its stream).
  if (uncompressed != expected) {
    fail(path, "binary_compressed uncompressed size " + std::to_string(uncompressed) +
                   " != POINTS*record size = " + std::to_string(expected));
  }
  if (compressed == 0 || uncompressed > compressed * kMaxLzfRatio) {
    fail(path, "binary_compressed sizes are impossible: " + std::to_string(compressed) +
                   " compressed bytes cannot hold " + std::to_string(uncompressed));
  }
  std::vector<std::uint8_t> packed(compressed);
  in.read(reinterpret_cast<char*>(packed.data()), static_cast<std::streamsize>(compressed));
  if (static_cast<std::uint64_t>(in.gcount()) != compressed) {
    fail(path, "cannot read the compressed data");
  }
  // Not zero-filled: the decompression writes every byte or throws.
  std::unique_ptr<std::uint8_t[]> data(new std::uint8_t[expected]);
  try {
    lzfDecompressInto(packed.data(), packed.size(), data.get(), static_cast<std::size_t>(expected));
  } catch (const InputError& e) {
    fail(path, std::string("corrupt binary_compressed data: ") + e.what());
  }
  packed = {};
  // Fields are stored one after the other: all points' x, then all y, ...
  std::vector<Locator> loc(h.fields.size());
  std::uint64_t block = 0;
  for (std::size_t f = 0; f < h.fields.size(); ++f) {
    loc[f] = {data.get() + block, h.fields[f].bytes()};
    block += h.fields[f].bytes() * h.points;
  }
  CloudBuilder builder(path, h);
  builder.append(loc, h.points);
  return builder.finish();
}

// ---------------------------------------------------------------------------------------------
// Writing

void appendFloat(std::string& out, float v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  (void)ec;
  out.append(buf, ptr);
}

template <typename T>
void appendRaw(std::vector<std::uint8_t>& out, T v) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}

}  // namespace

const char* toString(PcdEncoding encoding) {
  switch (encoding) {
    case PcdEncoding::kAscii:
      return "ascii";
    case PcdEncoding::kBinary:
      return "binary";
    case PcdEncoding::kBinaryCompressed:
      return "binary_compressed";
  }
  return "?";
}

PointCloud readPcd(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) fail(path, "no such file");
  if (fs::is_directory(status)) fail(path, "is a directory, not a PCD file");
  const std::uintmax_t file_size = fs::file_size(path, ec);
  if (ec) fail(path, "cannot determine the file size");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the file");

  const Header header = pcd::parseHeader(path, in, file_size);
  in.clear();
  in.seekg(static_cast<std::streamoff>(header.data_offset));
  if (!in) fail(path, "cannot seek to the data");
  const std::uint64_t body_bytes = file_size - header.data_offset;
  switch (header.data) {
    case DataKind::kAscii:
      return readAscii(path, in, header, body_bytes);
    case DataKind::kBinary:
      return readBinary(path, in, header, body_bytes);
    case DataKind::kBinaryCompressed:
      return readBinaryCompressed(path, in, header, body_bytes);
  }
  fail(path, "unknown DATA encoding");
}

void writePcd(const std::string& path, const PointCloud& cloud, PcdEncoding encoding) {
  const std::size_t n = cloud.points.size();
  if (static_cast<std::uint64_t>(cloud.width) * cloud.height != n) {
    fail(path, "cannot write: width*height = " + std::to_string(cloud.width) + "*" +
                   std::to_string(cloud.height) + " but the cloud has " + std::to_string(n) +
                   " points");
  }
  if (!cloud.colors.empty() && cloud.colors.size() != n) {
    fail(path, "cannot write: " + std::to_string(cloud.colors.size()) + " colors for " +
                   std::to_string(n) + " points");
  }
  if (!cloud.labels.empty() && cloud.labels.size() != n) {
    fail(path, "cannot write: " + std::to_string(cloud.labels.size()) + " labels for " +
                   std::to_string(n) + " points");
  }
  const auto color = [&](std::size_t i) -> std::uint32_t {
    return cloud.colors.empty() ? 0u : cloud.colors[i];
  };
  const auto label = [&](std::size_t i) -> std::uint32_t {
    return cloud.labels.empty() ? 0u : cloud.labels[i];
  };

  std::ostringstream header;
  header << "# .PCD v0.7 - Point Cloud Data file format\n"
         << "VERSION 0.7\n"
         << "FIELDS x y z rgb label\n"
         << "SIZE 4 4 4 4 4\n"
         << "TYPE F F F U U\n"
         << "COUNT 1 1 1 1 1\n"
         << "WIDTH " << cloud.width << "\n"
         << "HEIGHT " << cloud.height << "\n"
         << "VIEWPOINT 0 0 0 1 0 0 0\n"
         << "POINTS " << n << "\n"
         << "DATA " << toString(encoding) << "\n";

  OutputFile file(path);  // replaces `path` only once the whole cloud is written
  std::ofstream& out = file.stream();
  const std::string head = header.str();
  out.write(head.data(), static_cast<std::streamsize>(head.size()));

  constexpr std::size_t kRecord = 20;
  if (encoding == PcdEncoding::kAscii) {
    std::string text;
    text.reserve(64 * 1024 + 128);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3f& p = cloud.points[i];
      appendFloat(text, p.x());
      text += ' ';
      appendFloat(text, p.y());
      text += ' ';
      appendFloat(text, p.z());
      text += ' ';
      text += std::to_string(color(i));
      text += ' ';
      text += std::to_string(label(i));
      text += '\n';
      if (text.size() > 64 * 1024) {
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        text.clear();
      }
    }
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
  } else if (encoding == PcdEncoding::kBinary) {
    std::vector<std::uint8_t> buffer;
    buffer.reserve(kRecord * std::min<std::size_t>(n, 1 << 16));
    for (std::size_t i = 0; i < n; ++i) {
      appendRaw(buffer, cloud.points[i].x());
      appendRaw(buffer, cloud.points[i].y());
      appendRaw(buffer, cloud.points[i].z());
      appendRaw(buffer, color(i));
      appendRaw(buffer, label(i));
      if (buffer.size() >= kRecord * (1 << 16) || i + 1 == n) {
        out.write(reinterpret_cast<const char*>(buffer.data()),
                  static_cast<std::streamsize>(buffer.size()));
        buffer.clear();
      }
    }
  } else {
    const std::uint64_t data_size = static_cast<std::uint64_t>(n) * kRecord;
    if (data_size > std::numeric_limits<std::uint32_t>::max()) {
      fail(path, "cannot write: binary_compressed holds at most 4 GiB of point data");
    }
    std::vector<std::uint8_t> soa;
    soa.reserve(data_size);
    for (int f = 0; f < 5; ++f) {
      for (std::size_t i = 0; i < n; ++i) {
        if (f < 3) {
          appendRaw(soa, cloud.points[i][f]);
        } else {
          appendRaw(soa, f == 3 ? color(i) : label(i));
        }
      }
    }
    const std::vector<std::uint8_t> packed = lzfCompress(soa.data(), soa.size());
    if (packed.size() > std::numeric_limits<std::uint32_t>::max()) {
      fail(path, "cannot write: compressed data larger than 4 GiB");
    }
    std::vector<std::uint8_t> sizes;
    appendRaw(sizes, static_cast<std::uint32_t>(packed.size()));
    appendRaw(sizes, static_cast<std::uint32_t>(data_size));
    out.write(reinterpret_cast<const char*>(sizes.data()), 8);
    out.write(reinterpret_cast<const char*>(packed.data()),
              static_cast<std::streamsize>(packed.size()));
  }
  file.commit();
}

}  // namespace cairn::perception
