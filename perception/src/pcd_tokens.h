#pragma once
// Token parsing shared by the PCD header and ASCII body readers (pcd_io.cpp, pcd_header.cpp):
// whitespace splitting and exact number parsing (the whole token, no locale).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cairn::perception::pcd {

/// The tokens of `line` separated by spaces, tabs or CRs.
std::vector<std::string_view> splitTokens(std::string_view line);
/// The whole token as an unsigned decimal, or nullopt.
std::optional<std::uint64_t> parseUnsigned(std::string_view token);
/// The whole token as a signed decimal (a leading '+' allowed), or nullopt.
std::optional<std::int64_t> parseSigned(std::string_view token);
/// The whole token as a double (nullopt when out of range), or nullopt.
std::optional<double> parseDouble(std::string_view token);
/// The whole token as a float; values beyond the float range saturate to +-infinity or round
/// to zero through double.
std::optional<float> parseFloat(std::string_view token);
/// At most 40 printable characters of `s` in single quotes, for messages.
std::string quoted(std::string_view s);

}  // namespace cairn::perception::pcd
