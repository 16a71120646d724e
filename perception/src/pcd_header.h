#pragma once
// The header of a PCD file as the reader (pcd_io.cpp) uses it: the fields and their binary
// layout, the point count and the encoding of the body, parsed and checked against hard limits
// before anything is allocated for the body.
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

namespace cairn::perception::pcd {

// Limits on what a header may declare; all checked before anything is allocated.
inline constexpr std::size_t kMaxHeaderBytes = 1 << 20;   // the header must end within 1 MiB
inline constexpr std::size_t kMaxFields = 1024;           // FIELDS entries
inline constexpr std::uint64_t kMaxFieldCount = 1 << 20;  // COUNT of one field
inline constexpr std::uint64_t kMaxPointStep = 1 << 20;   // bytes of one point record

/// Throws InputError("<path>: <problem>").
[[noreturn]] void fail(const std::string& path, const std::string& problem);

/// The DATA encoding of the body.
enum class DataKind { kAscii, kBinary, kBinaryCompressed };

/// One FIELDS entry with its SIZE, TYPE and COUNT.
struct Field {
  std::string name;
  char type = 'F';           // 'F', 'I' or 'U'
  int size = 4;              // bytes of one element
  std::uint64_t count = 1;   // elements
  std::uint64_t offset = 0;  // bytes from the start of a record (binary layout)
  std::uint64_t bytes() const { return static_cast<std::uint64_t>(size) * count; }
};

/// A checked header: at least one point, x y z present with COUNT 1, layout within the limits.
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

/// Reads the header from the start of `in` (a file of `file_size` bytes); data_offset is where
/// the body starts. @throws InputError naming `path` and the header line for an unknown or
/// repeated keyword, malformed values, inconsistent lists, POINTS != WIDTH*HEIGHT, more than
/// kMaxPcdPoints points, or missing x / y / z.
Header parseHeader(const std::string& path, std::istream& in, std::uint64_t file_size);

}  // namespace cairn::perception::pcd
