#pragma once
// Shared by cairn's libFuzzer targets (docs/fuzzing.md). The contract every target checks: a
// reader given any bytes returns a value or throws cairn::InputError. Any other exception
// escapes LLVMFuzzerTestOneInput and libFuzzer reports it (an uncaught exception aborts), as it
// reports ASan / UBSan findings, allocations above -malloc_limit_mb and inputs above
// -rss_limit_mb.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "cairn/core/error.h"

namespace cairn::fuzz {

/// A file of this process in the temporary directory holding `data` (readers that take a path).
inline const std::string& fileWith(const std::uint8_t* data, std::size_t size,
                                   const char* suffix) {
  static const std::string path = (std::filesystem::temp_directory_path() /
                                   ("cairn_fuzz_" + std::to_string(::getpid()) + suffix))
                                      .string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// The JSON document of the bytes, or nothing when they are not JSON (the parser is not ours).
inline std::optional<nlohmann::json> jsonOf(const std::uint8_t* data, std::size_t size) {
  nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

/// Runs f(); an InputError is the expected answer to bad input.
template <class F>
void expectValueOrInputError(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  }
}

}  // namespace cairn::fuzz
