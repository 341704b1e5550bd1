// The one place that decides how the hot per-pixel and per-feature kernels are dispatched
// (apps/vision/features.cpp, apps/vision/matcher.cpp, platform/sim/renderer.cpp).
//
// On x86-64 with GCC the kernels are also compiled for AVX2 (and the matcher's for POPCNT
// alone) and one clone is picked at load time by an ifunc resolver (function multi-versioning).
// Everywhere else the kernel is compiled once for the target's baseline: on aarch64 that
// baseline already includes Advanced SIMD (NEON), which the optimiser vectorises the same
// loops for, and a native popcount.
//
// Never under ThreadSanitizer: the ifunc resolvers run while the dynamic loader relocates
// the executable, before the TSan runtime is initialised, and the resolver's CPU-feature
// query then crashes or races. A TSan build takes the baseline path.
//
// Every path gives the same results bit for bit: none of the clones enables FMA (GCC's avx2
// target does not include it), and the build compiles with -ffp-contract=off so no
// multiply-add is fused on any target (aarch64 has fused multiply-add in its baseline).
#ifndef FSW_SIMD_DISPATCH_HPP
#define FSW_SIMD_DISPATCH_HPP

#if defined(__SANITIZE_THREAD__)
#define FSW_SIMD_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define FSW_SIMD_TSAN 1
#endif
#endif

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(FSW_SIMD_TSAN)
#define FSW_SIMD_CLONES 1
// A kernel of 32-bit integer and float lane arithmetic: AVX2 clone plus the baseline.
#define FSW_SIMD_KERNEL __attribute__((target_clones("avx2", "default")))
// A kernel dominated by 64-bit popcounts: AVX2, POPCNT-only and baseline clones.
#define FSW_SIMD_POPCOUNT_KERNEL __attribute__((target_clones("avx2", "popcnt", "default")))
#else
#define FSW_SIMD_CLONES 0
#define FSW_SIMD_KERNEL
#define FSW_SIMD_POPCOUNT_KERNEL
#endif

#endif  // FSW_SIMD_DISPATCH_HPP
