#pragma once
/// @file
/// Checked reads of JSON input: whole files (bounded, directories refused) and integers read
/// without narrowing. Every function throws InputError naming `what` (a file, or a field such as
/// "removal plan.steps[3].remove"), the value and the accepted range.

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>

#include "cairn/core/error.h"

namespace cairn {

/// The bytes of the regular file `path`, at most `max_bytes` (limit_name names that limit in the
/// message). @throws InputError when the file is missing, a directory or not a regular file,
/// larger than max_bytes, or cannot be read.
std::string readInputFile(const std::string& path, std::uint64_t max_bytes, const char* limit_name);

/// The parsed JSON file `path` (at most limits::kMaxJsonFileBytes).
/// @throws InputError as readInputFile, or naming the file when it is not valid JSON.
nlohmann::json readJsonFile(const std::string& path);

/// The integer j in [lo, hi], read without narrowing (4294967300 is not 4, 2.0 is not an integer).
/// @throws InputError "`what` is not an integer" or "`what` = v is outside [lo, hi]".
std::int64_t jsonInteger(const nlohmann::json& j, const std::string& what, std::int64_t lo,
                         std::int64_t hi);

/// An object id: an integer in [2, limits::kMaxObjectId] (1 is the table). @throws InputError
int jsonObjectId(const nlohmann::json& j, const std::string& what);

/// A non-negative integer up to 2^64 - 1 (a seed). @throws InputError for negatives, fractions.
std::uint64_t jsonUnsigned(const nlohmann::json& j, const std::string& what);

/// Throws InputError "`what` has N entries, more than the limit of L (cairn::limits::name)" when
/// j is an array or object with more than `limit` entries; does nothing otherwise.
void requireJsonSizeAtMost(const nlohmann::json& j, std::uint64_t limit, const char* limit_name,
                           const std::string& what);

/// Reads the optional field `key` of object j into *out (left as it is when j has no such key):
/// integers without narrowing (4294967297 is not 1, 2.5 is not 2), other types as nlohmann
/// converts them. @throws InputError "`where`.`key`: wrong type", or as jsonInteger /
/// jsonUnsigned naming "`where`.`key`".
template <class T>
void readJsonField(const nlohmann::json& j, const char* key, const std::string& where, T* out) {
  if (!j.is_object() || !j.contains(key)) return;
  try {
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      const std::string what = where + "." + key;
      if constexpr (std::is_unsigned_v<T>) {
        const std::uint64_t v = jsonUnsigned(j.at(key), what);
        throwInputErrorUnless(v <= std::numeric_limits<T>::max(),
                              what + " = " + std::to_string(v) + " is too large");
        *out = static_cast<T>(v);
      } else {
        *out = static_cast<T>(jsonInteger(j.at(key), what, std::numeric_limits<T>::min(),
                                          std::numeric_limits<T>::max()));
      }
    } else {
      *out = j.at(key).get<T>();
    }
  } catch (const nlohmann::json::exception&) {
    throw InputError(where + "." + key + ": wrong type");
  }
}

}  // namespace cairn
