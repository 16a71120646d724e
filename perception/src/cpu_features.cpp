#include "cpu_features.h"

#include <cstdlib>
#include <cstring>

namespace cairn::perception::detail {
namespace {

// 0: portable, 1: up to AVX, 2: up to AVX2.
int simdLimit() {
  static const int limit = [] {
    const char* v = std::getenv("CAIRN_SIMD");
    if (v && std::strcmp(v, "portable") == 0) return 0;
    if (v && std::strcmp(v, "avx") == 0) return 1;
    return 2;
  }();
  return limit;
}

}  // namespace

bool cpuHasAvx() {
  static const bool avx = simdLimit() >= 1 && __builtin_cpu_supports("avx");
  return avx;
}

bool cpuHasAvx2() {
  static const bool avx2 = simdLimit() >= 2 && __builtin_cpu_supports("avx2");
  return avx2;
}

}  // namespace cairn::perception::detail
