#include "cairn/core/limits.h"

#include "cairn/core/error.h"

namespace cairn::limits {

void requireAtMost(std::uint64_t value, std::uint64_t limit, const char* name,
                   const std::string& what) {
  if (value <= limit) return;
  throw InputError(what + ": " + std::to_string(value) + " exceeds the limit of " +
                   std::to_string(limit) + " (cairn::limits::" + name + ")");
}

}  // namespace cairn::limits
