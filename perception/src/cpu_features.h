#pragma once
// Which vector instruction sets the fit kernels may use: what the CPU has, limited by the
// environment variable CAIRN_SIMD ("portable": baseline SSE2 code only; "avx": AVX but no AVX2;
// unset or anything else: all the CPU has). Every vectorized kernel computes the same values as
// its portable fallback, so the limit changes only speed; tests use it to compare the paths on
// one machine. Read once, at the first call.

namespace cairn::perception::detail {

bool cpuHasAvx();
bool cpuHasAvx2();

}  // namespace cairn::perception::detail
