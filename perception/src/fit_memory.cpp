#include "cairn/perception/fit_memory.h"

#include "fit_memory.h"

namespace cairn::perception {

std::size_t FitMemory::bytes() const {
  std::size_t n = 0;
  for (const auto& [id, o] : objects)
    if (o) n += o->bytes();
  return n;
}

}  // namespace cairn::perception
