#pragma once
// require(condition, message_fn): throws InputError(message_fn()) when `condition` is false. The
// message is built only on failure: the conversions check every object, Gaussian, edge and
// sample index, and building the error strings eagerly was a large part of their cost.
// Private to dds/src.

#include <utility>

#include "cairn/core/error.h"

namespace cairn::dds::detail {

template <class MessageFn>
inline void require(bool condition, MessageFn&& message) {
  if (!condition) throw InputError(std::forward<MessageFn>(message)());
}

}  // namespace cairn::dds::detail
