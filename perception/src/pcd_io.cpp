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

namespace cairn {
namespace {

// Limits on what a header may declare; all checked before anything is allocated.
constexpr std::size_t kMaxHeaderBytes = 1 << 20;   // the header must end within 1 MiB
constexpr std::size_t kMaxFields = 1024;           // FIELDS entries
constexpr std::uint64_t kMaxFieldCount = 1 << 20;  // COUNT of one field
constexpr std::uint64_t kMaxPointStep = 1 << 20;   // bytes of one point record
// LZF encodes at most 264 output bytes in 3 input bytes, so no valid stream expands beyond 88x.
constexpr std::uint64_t kMaxLzfRatio = 88;
// Binary data is read in chunks of this many points so the raw body is never held in full.
constexpr std::uint64_t kChunkPoints = 1 << 16;

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw InputError(path + ": " + problem);
}

enum class DataKind { kAscii, kBinary, kBinaryCompressed };

struct Field {
  std::string name;
  char type = 'F';           // 'F', 'I' or 'U'
  int size = 4;              // bytes of one element
  std::uint64_t count = 1;   // elements
  std::uint64_t offset = 0;  // bytes from the start of a record (binary layout)
  std::uint64_t bytes() const { return static_cast<std::uint64_t>(size) * count; }
};

struct Header {
  std::vector<Field> fields;
  std::uint64_t width = 0;
  std::uint64_t height = 0;
  std::uint64_t points = 0;
  std::uint64_t point_step = 0;
  std::uint64_t values_per_point = 0;  // sum of COUNT (ASCII tokens per line)
  DataKind data = DataKind::kAscii;
  std::uint64_t data_offset = 0;                       // byte offset of the body in the file
  int x = -1, y = -1, z = -1, color = -1, label = -1;  // field indices
};

std::vector<std::string_view> splitTokens(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

std::optional<std::uint64_t> parseUnsigned(std::string_view token) {
  std::uint64_t value = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::optional<std::int64_t> parseSigned(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  std::int64_t value = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::optional<double> parseDouble(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  double value = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ptr != end || ec != std::errc()) return std::nullopt;  // includes out of range
  return value;
}

std::optional<float> parseFloat(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  float value = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ptr == end && ec == std::errc()) return value;
  // Out of float range (e.g. 1e-50 or 1e39): go through double, saturating.
  const auto d = parseDouble(token);
  if (!d) return std::nullopt;
  constexpr double kMax = std::numeric_limits<float>::max();
  if (*d > kMax) return std::numeric_limits<float>::infinity();
  if (*d < -kMax) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(*d);
}

std::string quoted(std::string_view s) {
  std::string out = "'";
  for (char c : s.substr(0, 40)) out += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > 40) out += "...";
  return out + "'";
}

// ---------------------------------------------------------------------------------------------
// Header

Header parseHeader(const std::string& path, std::ifstream& in, std::uint64_t file_size) {
  const std::size_t to_read =
      static_cast<std::size_t>(std::min<std::uint64_t>(file_size, kMaxHeaderBytes));
  std::string buffer(to_read, '\0');
  in.read(buffer.data(), static_cast<std::streamsize>(to_read));
  if (static_cast<std::size_t>(in.gcount()) != to_read) fail(path, "cannot read the file");

  std::optional<std::vector<std::string_view>> fields, sizes, types, counts, viewpoint;
  std::optional<std::uint64_t> width, height, points;
  std::optional<std::string_view> version, data;
  Header header;
  std::size_t pos = 0;
  int line_number = 0;
  while (!data) {
    if (pos >= buffer.size()) {
      if (buffer.size() >= kMaxHeaderBytes) fail(path, "no DATA line in the first 1 MiB");
      fail(path, file_size == 0 ? "empty file" : "header ends without a DATA line");
    }
    std::size_t end = buffer.find('\n', pos);
    if (end == std::string::npos) {
      if (buffer.size() >= kMaxHeaderBytes) fail(path, "header line longer than 1 MiB");
      end = buffer.size();  // the last line of a file without a trailing newline
    }
    const std::string_view line(buffer.data() + pos, end - pos);
    pos = std::min(end + 1, buffer.size());
    ++line_number;
    const auto where = [&] { return "header line " + std::to_string(line_number) + ": "; };
    auto tokens = splitTokens(line);
    if (tokens.empty() || tokens.front().front() == '#') continue;
    for (std::string_view t : tokens) {
      for (char c : t) {
        if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) {
          fail(path, where() + "not a PCD header (binary garbage)");
        }
      }
    }
    const std::string_view key = tokens.front();
    std::vector<std::string_view> values(tokens.begin() + 1, tokens.end());
    auto once = [&](auto& slot, auto value) {
      if (slot) fail(path, where() + std::string(key) + " appears twice");
      slot = value;
    };
    auto single_unsigned = [&]() -> std::uint64_t {
      if (values.size() != 1) fail(path, where() + std::string(key) + " needs one value");
      const auto v = parseUnsigned(values[0]);
      if (!v) fail(path, where() + std::string(key) + " " + quoted(values[0]) + " is not a count");
      return *v;
    };
    if (key == "VERSION") {
      if (values.size() != 1) fail(path, where() + "VERSION needs one value");
      static const std::array<std::string_view, 6> known = {"0.7", ".7", "0.6", ".6", "0.5", ".5"};
      if (std::find(known.begin(), known.end(), values[0]) == known.end()) {
        fail(path, where() + "unsupported VERSION " + quoted(values[0]));
      }
      once(version, values[0]);
    } else if (key == "FIELDS" || key == "COLUMNS") {
      if (values.empty()) fail(path, where() + "FIELDS lists no field");
      if (values.size() > kMaxFields) fail(path, where() + "more than 1024 FIELDS");
      once(fields, values);
    } else if (key == "SIZE") {
      once(sizes, values);
    } else if (key == "TYPE") {
      once(types, values);
    } else if (key == "COUNT") {
      once(counts, values);
    } else if (key == "WIDTH") {
      once(width, single_unsigned());
    } else if (key == "HEIGHT") {
      once(height, single_unsigned());
    } else if (key == "POINTS") {
      once(points, single_unsigned());
    } else if (key == "VIEWPOINT") {
      if (values.size() != 7) fail(path, where() + "VIEWPOINT needs 7 numbers");
      for (std::string_view v : values) {
        const auto d = parseDouble(v);
        if (!d || !std::isfinite(*d)) fail(path, where() + "VIEWPOINT value " + quoted(v));
      }
      once(viewpoint, values);
    } else if (key == "DATA") {
      if (values.size() != 1) fail(path, where() + "DATA needs one value");
      if (values[0] == "ascii") {
        header.data = DataKind::kAscii;
      } else if (values[0] == "binary") {
        header.data = DataKind::kBinary;
      } else if (values[0] == "binary_compressed") {
        header.data = DataKind::kBinaryCompressed;
      } else {
        fail(path, where() + "unknown DATA encoding " + quoted(values[0]));
      }
      data = values[0];
    } else {
      fail(path, where() + "unknown header keyword " + quoted(key));
    }
  }
  header.data_offset = pos;

  if (!fields) fail(path, "missing FIELDS header line");
  const std::size_t n = fields->size();
  auto check_len = [&](const auto& list, const char* name) {
    if (list && list->size() != n) {
      fail(path, std::string(name) + " has " + std::to_string(list->size()) +
                     " entries but FIELDS has " + std::to_string(n));
    }
  };
  check_len(sizes, "SIZE");
  check_len(types, "TYPE");
  check_len(counts, "COUNT");
  std::uint64_t offset = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Field f;
    f.name = std::string((*fields)[i]);
    if (sizes) {
      const auto s = parseUnsigned((*sizes)[i]);
      if (!s || (*s != 1 && *s != 2 && *s != 4 && *s != 8)) {
        fail(path, "field " + f.name + ": SIZE " + quoted((*sizes)[i]) + " is not 1, 2, 4 or 8");
      }
      f.size = static_cast<int>(*s);
    }
    if (types) {
      const std::string_view t = (*types)[i];
      if (t.size() != 1 || (t[0] != 'F' && t[0] != 'I' && t[0] != 'U')) {
        fail(path, "field " + f.name + ": TYPE " + quoted(t) + " is not F, I or U");
      }
      f.type = t[0];
    }
    if (f.type == 'F' && f.size != 4 && f.size != 8) {
      fail(path, "field " + f.name + ": TYPE F needs SIZE 4 or 8, not " + std::to_string(f.size));
    }
    if (counts) {
      const auto c = parseUnsigned((*counts)[i]);
      if (!c || *c < 1 || *c > kMaxFieldCount) {
        fail(path, "field " + f.name + ": COUNT " + quoted((*counts)[i]) + " is not in 1..2^20");
      }
      f.count = *c;
    }
    f.offset = offset;
    offset += f.bytes();
    if (offset > kMaxPointStep) fail(path, "a point record is larger than 1 MiB");
    header.values_per_point += f.count;
    header.fields.push_back(std::move(f));
  }
  header.point_step = offset;

  // Point layout. Older files may give only POINTS or only WIDTH.
  if (height && !width) fail(path, "HEIGHT given without WIDTH");
  if (!width && !points) fail(path, "missing WIDTH and POINTS header lines");
  if (!width) {
    width = *points;
    height = 1;
  }
  if (!height) height = 1;
  if (*width > std::numeric_limits<std::uint32_t>::max() ||
      *height > std::numeric_limits<std::uint32_t>::max()) {
    fail(path, "WIDTH or HEIGHT larger than 2^32-1");
  }
  const std::uint64_t product = *width * *height;  // both < 2^32: no overflow
  if (!points) points = product;
  if (*points != product) {
    fail(path, "POINTS " + std::to_string(*points) +
                   " != WIDTH*HEIGHT = " + std::to_string(*width) + "*" + std::to_string(*height));
  }
  if (*points > kMaxPcdPoints) {
    fail(path, "POINTS " + std::to_string(*points) + " exceeds the limit of " +
                   std::to_string(kMaxPcdPoints) + " points");
  }
  if (*points == 0) fail(path, "the cloud has no points (POINTS 0)");
  header.width = *width;
  header.height = *height;
  header.points = *points;

  for (std::size_t i = 0; i < n; ++i) {
    const Field& f = header.fields[i];
    int* slot = nullptr;
    if (f.name == "x") slot = &header.x;
    if (f.name == "y") slot = &header.y;
    if (f.name == "z") slot = &header.z;
    if (f.name == "label") slot = &header.label;
    if (f.name == "rgb" || f.name == "rgba") {
      if (header.color >= 0) fail(path, "more than one rgb/rgba field");
      if (f.size != 4) fail(path, "field " + f.name + " must have SIZE 4");
      slot = &header.color;
    }
    if (!slot) continue;
    if (*slot >= 0) fail(path, "field " + f.name + " appears twice");
    if (f.count != 1) fail(path, "field " + f.name + " must have COUNT 1");
    *slot = static_cast<int>(i);
  }
  if (header.x < 0 || header.y < 0 || header.z < 0) {
    fail(path, std::string("no ") +
                   (header.x < 0   ? "x"
                    : header.y < 0 ? "y"
                                   : "z") +
                   " field: x, y and z are required");
  }
  return header;
}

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
  const std::uint64_t need = h.points * h.point_step;
  if (body_bytes < need) {
    fail(path, "truncated binary data: the header needs " + std::to_string(need) +
                   " bytes, the file has " + std::to_string(body_bytes));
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

// Decompresses LZF `data` into `out` (expected_size bytes, fully written on success).
void lzfDecompressInto(const std::uint8_t* data, std::size_t size, std::uint8_t* out,
                       std::size_t expected_size) {
  std::size_t ip = 0;
  std::size_t op = 0;
  while (ip < size) {
    const unsigned ctrl = data[ip++];
    if (ctrl < 32) {
      const std::size_t n = ctrl + 1;
      if (n > size - ip) throw InputError("LZF literal run goes past the end of the input");
      if (n > expected_size - op)
        throw InputError("LZF data decompresses to more bytes than expected");
      if (ip + 32 <= size && op + 32 <= expected_size) {
        std::memcpy(out + op, data + ip, 32);  // fixed size: no call; the excess is rewritten
      } else {
        std::memcpy(out + op, data + ip, n);
      }
      ip += n;
      op += n;
    } else {
      std::size_t len = ctrl >> 5;
      std::size_t back = (ctrl & 0x1F) << 8;
      if (ip >= size) throw InputError("LZF back reference cut off at the end of the input");
      if (len == 7) {
        len += data[ip++];
        if (ip >= size) throw InputError("LZF back reference cut off at the end of the input");
      }
      back += data[ip++];
      len += 2;
      if (back + 1 > op) throw InputError("LZF back reference before the start of the output");
      if (len > expected_size - op)
        throw InputError("LZF data decompresses to more bytes than expected");
      std::uint8_t* o = out + op;
      const std::uint8_t* r = o - back - 1;
      op += len;
      const std::size_t d = back + 1;  // distance: o[k] = o[k - d]
      if (op + 8 > expected_size) {
        for (std::size_t k = 0; k < len; ++k) o[k] = r[k];  // at the very end: byte by byte
      } else if (d >= 8) {
        // 8-byte steps: each reads only bytes written before it (d >= 8). The last one may
        // write up to 7 bytes past this copy, still inside the output; later data overwrites
        // them.
        for (std::size_t k = 0; k < len; k += 8) std::memcpy(o + k, r + k, 8);
      } else {
        // A short period d (e.g. a repeated 4-byte NaN): the first 8 bytes one by one, then
        // 8-byte steps from D = the smallest multiple of d that is >= 8 back, which holds the
        // same bytes because the output has period d from r on.
        const std::size_t head = std::min<std::size_t>(len, 8);
        for (std::size_t k = 0; k < head; ++k) o[k] = r[k];
        const std::size_t D = d * ((8 + d - 1) / d);
        for (std::size_t k = 8; k < len; k += 8) std::memcpy(o + k, o + k - D, 8);
      }
    }
  }
  if (op != expected_size) {
    throw InputError("LZF data decompresses to " + std::to_string(op) + " bytes, expected " +
                     std::to_string(expected_size));
  }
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

std::vector<std::uint8_t> lzfCompress(const std::uint8_t* data, std::size_t size) {
  constexpr std::size_t kHashBits = 16;
  constexpr std::size_t kMaxLiteral = 32;
  constexpr std::size_t kMaxOffset = 1 << 13;  // offset - 1 fits 13 bits
  constexpr std::size_t kMaxMatch = 264;       // 2 + 7 + 255
  std::vector<std::uint8_t> out;
  out.reserve(size + size / 32 + 16);
  std::vector<std::int64_t> table(std::size_t{1} << kHashBits, -1);
  auto hash = [&](std::size_t i) {
    const std::uint32_t v =
        (std::uint32_t{data[i]} << 16) | (std::uint32_t{data[i + 1]} << 8) | data[i + 2];
    return static_cast<std::size_t>((v * 2654435761u) >> (32 - kHashBits));
  };
  std::size_t literal_start = 0;
  auto flush_literals = [&](std::size_t end) {
    while (literal_start < end) {
      const std::size_t n = std::min(kMaxLiteral, end - literal_start);
      out.push_back(static_cast<std::uint8_t>(n - 1));
      out.insert(out.end(), data + literal_start, data + literal_start + n);
      literal_start += n;
    }
  };
  std::size_t i = 0;
  while (i < size) {
    if (i + 2 < size) {
      const std::size_t h = hash(i);
      const std::int64_t ref = table[h];
      table[h] = static_cast<std::int64_t>(i);
      if (ref >= 0 && i - static_cast<std::size_t>(ref) - 1 < kMaxOffset &&
          std::memcmp(data + ref, data + i, 3) == 0) {
        const auto r = static_cast<std::size_t>(ref);
        const std::size_t max_len = std::min(kMaxMatch, size - i);
        std::size_t len = 3;
        while (len < max_len && data[r + len] == data[i + len]) ++len;
        flush_literals(i);
        const std::size_t off = i - r - 1;
        const std::size_t l = len - 2;
        if (l < 7) {
          out.push_back(static_cast<std::uint8_t>((l << 5) | (off >> 8)));
        } else {
          out.push_back(static_cast<std::uint8_t>((7 << 5) | (off >> 8)));
          out.push_back(static_cast<std::uint8_t>(l - 7));
        }
        out.push_back(static_cast<std::uint8_t>(off & 0xFF));
        for (std::size_t j = i + 1; j < i + len && j + 2 < size; ++j) {
          table[hash(j)] = static_cast<std::int64_t>(j);
        }
        i += len;
        literal_start = i;
        continue;
      }
    }
    ++i;
  }
  flush_literals(size);
  return out;
}

std::vector<std::uint8_t> lzfDecompress(const std::uint8_t* data, std::size_t size,
                                        std::size_t expected_size) {
  std::vector<std::uint8_t> out(expected_size);
  lzfDecompressInto(data, size, out.data(), expected_size);
  return out;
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

  const Header header = parseHeader(path, in, file_size);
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

  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(path, "cannot open for writing");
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
  out.close();
  if (!out) fail(path, "write failed");
}

}  // namespace cairn
