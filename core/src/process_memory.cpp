#include "cairn/core/process_memory.h"

#include <cstdlib>  // defines __GLIBC__ on glibc systems

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace cairn {

bool keepFreedMemory() noexcept {
#if defined(__GLIBC__)
  // 32 MiB is glibc's largest mmap threshold on 64-bit systems (HEAP_MAX_SIZE / 2).
  constexpr int kMmapThreshold = 32 * 1024 * 1024;
  constexpr int kNeverTrim = 2047 * 1024 * 1024;  // largest int in whole MiB: never reached
  return mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1 &&
         mallopt(M_TRIM_THRESHOLD, kNeverTrim) == 1;
#else
  return false;
#endif
}

}  // namespace cairn
