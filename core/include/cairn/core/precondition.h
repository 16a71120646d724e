#pragma once
/// @file
/// Checked preconditions: a documented `@pre` of a function, tested where it is cheap. A
/// violated precondition is a programming error and throws std::logic_error (cairn/core/error.h),
/// never InputError: callers validate user input before.

namespace cairn {

/// Throws std::logic_error("precondition violated: " + what).
[[noreturn]] void throwPreconditionViolated(const char* what);

/// @throws std::logic_error("precondition violated: " + what) unless `condition` holds. Inline:
/// cheap enough for per-sample accessors.
inline void requirePrecondition(bool condition, const char* what) {
  if (!condition) throwPreconditionViolated(what);
}

}  // namespace cairn
