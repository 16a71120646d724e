#pragma once
/// @file
/// Checked reads of JSON input: whole files (bounded, directories refused) and integers read
/// without narrowing. Every function throws InputError naming `what` (a file, or a field such as
/// "removal plan.steps[3].remove"), the value and the accepted range.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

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

}  // namespace cairn
