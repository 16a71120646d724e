#pragma once
/// @file
/// The two error channels of cairn.
///
/// User input that cannot be used (a malformed file, a bad option, an inconsistent message) throws
/// `cairn::InputError`; command-line tools map it to exit code 2. Violated developer assumptions
/// are programming errors and throw `std::logic_error`. Library code never aborts on user input.

#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace cairn {

/// Unusable user input: the message names the input (file, object, option) and the problem.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws `InputError(message)` unless `condition` holds.
inline void throwInputErrorUnless(bool condition, const std::string& message) {
  if (!condition) throw InputError(message);
}

/// Throws `InputError(message())` unless `condition` holds: the message is built only on
/// failure, for checks that run per object, sample or edge.
template <class MessageFn, class = std::enable_if_t<std::is_invocable_v<MessageFn&>>>
inline void throwInputErrorUnless(bool condition, MessageFn&& message) {
  if (!condition) throw InputError(message());
}

}  // namespace cairn
