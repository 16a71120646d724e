#pragma once
/// @file
/// The failure branch of an options struct's isValid(std::string* why), shared by cairn's
/// libraries (checked preconditions of functions: cairn/core/precondition.h). Include it from
/// .cpp files only: a file-local `fail` of the same signature would become ambiguous.

#include <string>

namespace cairn {

/// Stores `message` in *why when why is not null; returns false.
/// Typical use: `if (samples < 1) return fail(why, "samples must be >= 1");`
bool fail(std::string* why, const std::string& message);

}  // namespace cairn
