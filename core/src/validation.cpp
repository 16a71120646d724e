#include "cairn/core/validation.h"

namespace cairn {

bool fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

}  // namespace cairn
