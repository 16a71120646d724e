#pragma once
// Pieces of the report pages: escaping text into HTML, data into <script>, bytes into base64.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace cairn::report {

/// `text` with & < > " ' escaped, for HTML text and attribute values.
std::string escapeHtml(const std::string& text);

/// `j` as JavaScript source safe inside a <script> element ("</" written as "<\/"), ASCII only.
std::string scriptJson(const nlohmann::json& j);

/// Standard base64 (RFC 4648, with padding) of `size` bytes.
std::string base64(const std::uint8_t* data, std::size_t size);

/// base64 of the little-endian float32 values of `values` (decoded in the page with
/// new Float32Array on the bytes).
std::string base64Floats(const std::vector<float>& values);

/// A number rounded to `digits` decimals (keeps the embedded data small).
double rounded(double value, int digits);

}  // namespace cairn::report
