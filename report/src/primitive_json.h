#pragma once
// A primitive as the report pages draw it (frame C, metres):
// {"type": "box", "c": [x, y, z], "q": [w, x, y, z], "s": [a, b, c]} (full edge lengths),
// {"type": "cylinder", "c": [...], "axis": [...], "r": R, "h": H} or
// {"type": "sphere", "c": [...], "r": R}; values rounded to 0.1 mm / 1e-4.

#include <nlohmann/json.hpp>

#include "cairn/core/primitive.h"

namespace cairn::report {

nlohmann::json primitiveJson(const Primitive& primitive);

}  // namespace cairn::report
