#include "cairn/core/json_read.h"

#include <filesystem>
#include <fstream>
#include <limits>

#include "cairn/core/error.h"
#include "cairn/core/limits.h"

namespace cairn {

std::string readInputFile(const std::string& path, std::uint64_t max_bytes,
                          const char* limit_name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  throwInputErrorUnless(!ec && fs::exists(status), path + ": no such file");
  throwInputErrorUnless(!fs::is_directory(status), path + ": is a directory, not a file");
  std::uint64_t size = 0;
  if (fs::is_regular_file(status)) {
    size = fs::file_size(path, ec);
    throwInputErrorUnless(!ec, path + ": cannot determine the file size");
    limits::requireAtMost(size, max_bytes, limit_name, path + ": file size in bytes");
  }
  std::ifstream in(path, std::ios::binary);
  throwInputErrorUnless(in.good(), path + ": cannot open");
  std::string bytes;
  if (fs::is_regular_file(status)) {
    bytes.resize(static_cast<std::size_t>(size));
    in.read(bytes.data(), static_cast<std::streamsize>(size));
    throwInputErrorUnless(static_cast<std::uint64_t>(in.gcount()) == size, path + ": read failed");
  } else {  // a pipe or device: read in chunks up to the limit
    char chunk[1 << 16];
    while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
      bytes.append(chunk, static_cast<std::size_t>(in.gcount()));
      limits::requireAtMost(bytes.size(), max_bytes, limit_name, path + ": bytes read");
    }
  }
  return bytes;
}

nlohmann::json readJsonFile(const std::string& path) {
  const std::string text = readInputFile(path, limits::kMaxJsonFileBytes, "kMaxJsonFileBytes");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ": not valid JSON (" + e.what() + ")");
  }
}

std::int64_t jsonInteger(const nlohmann::json& j, const std::string& what, std::int64_t lo,
                         std::int64_t hi) {
  const auto range = [&] { return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]"; };
  throwInputErrorUnless(j.is_number_integer(), [&] { return what + " is not an integer"; });
  if (j.is_number_unsigned()) {
    const std::uint64_t u = j.get<std::uint64_t>();
    throwInputErrorUnless(
        u <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()) &&
            static_cast<std::int64_t>(u) >= lo && static_cast<std::int64_t>(u) <= hi,
        [&] { return what + " = " + std::to_string(u) + " is outside " + range(); });
    return static_cast<std::int64_t>(u);
  }
  const std::int64_t v = j.get<std::int64_t>();
  throwInputErrorUnless(v >= lo && v <= hi,
                        [&] { return what + " = " + std::to_string(v) + " is outside " + range(); });
  return v;
}

int jsonObjectId(const nlohmann::json& j, const std::string& what) {
  return static_cast<int>(jsonInteger(j, what, 2, limits::kMaxObjectId));
}

std::uint64_t jsonUnsigned(const nlohmann::json& j, const std::string& what) {
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  return static_cast<std::uint64_t>(
      jsonInteger(j, what, 0, std::numeric_limits<std::int64_t>::max()));
}

void requireJsonSizeAtMost(const nlohmann::json& j, std::uint64_t limit, const char* limit_name,
                           const std::string& what) {
  if (!j.is_array() && !j.is_object()) return;
  if (j.size() <= limit) return;
  throw InputError(what + " has " + std::to_string(j.size()) + " entries, more than the limit of " +
                   std::to_string(limit) + " (cairn::limits::" + limit_name + ")");
}

}  // namespace cairn
