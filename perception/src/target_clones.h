#pragma once
// CAIRN_CLONES_AVX2: compiles a kernel for AVX2 and for the baseline, picked at load time by an
// IFUNC resolver (GCC / clang target_clones). Under ThreadSanitizer the resolver is instrumented
// and runs during relocation, before the TSan runtime is initialized (a segfault in
// __tsan_func_entry at load, scripts/tsan.sh): there the kernels are compiled once, for the
// baseline.
#if defined(__SANITIZE_THREAD__)
#define CAIRN_NO_TARGET_CLONES 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define CAIRN_NO_TARGET_CLONES 1
#endif
#endif

#if defined(CAIRN_NO_TARGET_CLONES)
#define CAIRN_CLONES_AVX2
#else
#define CAIRN_CLONES_AVX2 __attribute__((target_clones("avx2", "default")))
#endif
