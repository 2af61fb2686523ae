// UAV_SIMD_CLONES: compiles a hot fallback loop for AVX-512, AVX2 and the baseline, picked at
// load time by the CPU (GCC / Clang function multiversioning on x86-64; empty elsewhere).
// Only vector width changes: no FMA contraction (ISO C++ mode), so results are bit-identical.
#pragma once

// Off under sanitizers: the ifunc resolver runs before the sanitizer runtime is up
// (ThreadSanitizer crashes at start-up). Clang reports sanitizers through __has_feature only.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define UAV_SANITIZER_BUILD 1
#endif
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__) &&  \
    !defined(UAV_SANITIZER_BUILD)
#define UAV_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#define UAV_SIMD_CLONES_ON 1
#else
#define UAV_SIMD_CLONES
#endif
