#include "cairn/core/precondition.h"

#include <stdexcept>
#include <string>

namespace cairn {

void throwPreconditionViolated(const char* what) {
  throw std::logic_error(std::string("precondition violated: ") + what);
}

}  // namespace cairn
