#include "pcd_header.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>

#include "cairn/core/error.h"
#include "cairn/perception/pcd_io.h"
#include "pcd_tokens.h"

namespace cairn::perception::pcd {
namespace {

// The header's keyword lines as read (each once, in any order); the views point into `buffer`.
struct HeaderLines {
  std::string buffer;
  std::optional<std::vector<std::string_view>> fields, sizes, types, counts, viewpoint;
  std::optional<std::uint64_t> width, height, points;
  std::optional<std::string_view> version, data;
  DataKind kind = DataKind::kAscii;
  std::uint64_t data_offset = 0;  // where the body starts
};

// Reads the keyword lines up to and including DATA.
// Filled in place: the views point into out->buffer, which must not move.
void readHeaderLines(const std::string& path, std::istream& in, std::uint64_t file_size,
                     HeaderLines* out) {
  HeaderLines& lines = *out;
  std::string& buffer = lines.buffer;
  const std::size_t to_read =
      static_cast<std::size_t>(std::min<std::uint64_t>(file_size, kMaxHeaderBytes));
  buffer.assign(to_read, '\0');
  in.read(buffer.data(), static_cast<std::streamsize>(to_read));
  if (static_cast<std::size_t>(in.gcount()) != to_read) fail(path, "cannot read the file");
  auto& fields = lines.fields;
  auto& sizes = lines.sizes;
  auto& types = lines.types;
  auto& counts = lines.counts;
  auto& viewpoint = lines.viewpoint;
  auto& width = lines.width;
  auto& height = lines.height;
  auto& points = lines.points;
  auto& version = lines.version;
  auto& data = lines.data;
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
        lines.kind = DataKind::kAscii;
      } else if (values[0] == "binary") {
        lines.kind = DataKind::kBinary;
      } else if (values[0] == "binary_compressed") {
        lines.kind = DataKind::kBinaryCompressed;
      } else {
        fail(path, where() + "unknown DATA encoding " + quoted(values[0]));
      }
      data = values[0];
    } else {
      fail(path, where() + "unknown header keyword " + quoted(key));
    }
  }
  lines.data_offset = pos;
}

// The fields with their binary offsets; sets values_per_point and point_step.
void layoutFields(const std::string& path, const HeaderLines& lines, Header* out) {
  Header& header = *out;
  const auto& fields = lines.fields;
  const auto& sizes = lines.sizes;
  const auto& types = lines.types;
  const auto& counts = lines.counts;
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
}

// WIDTH, HEIGHT and POINTS, consistent and within kMaxPcdPoints.
void pointCount(const std::string& path, const HeaderLines& lines, Header* out) {
  Header& header = *out;
  std::optional<std::uint64_t> width = lines.width, height = lines.height, points = lines.points;
  // Older files may give only POINTS or only WIDTH.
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
}

// The indices of x, y, z, rgb / rgba and label.
void locateFields(const std::string& path, Header* out) {
  Header& header = *out;
  const std::size_t n = header.fields.size();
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
}

}  // namespace

void fail(const std::string& path, const std::string& problem) {
  throw InputError(path + ": " + problem);
}

Header parseHeader(const std::string& path, std::istream& in, std::uint64_t file_size) {
  HeaderLines lines;
  readHeaderLines(path, in, file_size, &lines);
  Header header;
  header.data = lines.kind;
  header.data_offset = lines.data_offset;
  layoutFields(path, lines, &header);
  pointCount(path, lines, &header);
  locateFields(path, &header);
  return header;
}

}  // namespace cairn::perception::pcd
