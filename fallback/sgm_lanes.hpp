// The SGM fallback's 16-bit disparity lanes: vector types and helpers shared by its stages
// (sgm_disparity.cpp, sgm_aggregate.cpp). Internal to the fallback.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>

#include "fallback/simd_clones.hpp"  // UAV_SIMD_CLONES_ON, read below

// The vector helpers below are internal to the fallback and inlined: no ABI crosses them.
#pragma GCC diagnostic ignored "-Wpsabi"

// The hot stages as x86-64-v4 (AVX-512 with 16-bit lanes), x86-64-v3 (AVX2, POPCNT) and
// baseline clones; integer only, so every clone gives the same result.
#if defined(__x86_64__) && defined(UAV_SIMD_CLONES_ON)
#define UAV_SGM_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
// Stages with explicit x86-64-v4, v3 and baseline versions, where the v3 and v4 ones use
// instructions that a clone of the baseline cannot name (PHMINPOSUW through intrinsics).
#define UAV_SGM_VERSIONS 1
#else
#define UAV_SGM_CLONES
#endif

namespace uav::fallback::sgm {

using u16 = std::uint16_t;
constexpr int kLanes = 16;
/// Lanes left out of a path step: above every real L (<= 64 + 4000) and S (<= 32512), and
/// +P1 does not wrap.
constexpr u16 kBig = 0x7fff;
typedef u16 v16 __attribute__((vector_size(32)));
typedef short s16 __attribute__((vector_size(32)));

/// 16 lanes of 16 bits from / to memory (any alignment), as v16 or s16.
template <class V = v16>
inline V load(const u16* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class V>
inline void store(u16* p, V v) {
  std::memcpy(p, &v, sizeof v);
}
typedef std::uint8_t v8x16 __attribute__((vector_size(16)));
/// 16 byte costs (each <= 64) as 16-bit lanes.
inline v16 load_widen(const std::uint8_t* p) {
  v8x16 b;
  std::memcpy(&b, p, sizeof b);
  return __builtin_convertvector(b, v16);
}
inline v16 vmin(v16 a, v16 b) {
  return a < b ? a : b;
}
/// The smallest lane of a 16-lane vector (v16 or s16): four shuffle-and-min steps (halves,
/// quarters, pairs, neighbours).
template <class V>
inline auto hmin(V v) {
  auto m = [](V a, V b) { return a < b ? a : b; };
  v = m(v, __builtin_shuffle(v, V{8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7}));
  v = m(v, __builtin_shuffle(v, V{4, 5, 6, 7, 0, 1, 2, 3, 12, 13, 14, 15, 8, 9, 10, 11}));
  v = m(v, __builtin_shuffle(v, V{2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9, 14, 15, 12, 13}));
  v = m(v, __builtin_shuffle(v, V{1, 0, 3, 2, 5, 4, 7, 6, 9, 8, 11, 10, 13, 12, 15, 14}));
  return v[0];
}

/// Tests: the highest version of the explicitly versioned stages that they may take (-1: no
/// cap), so that the versions can be compared on one CPU. Set before a run, not during one.
inline std::atomic<int>& isa_level_cap() {
  static std::atomic<int> cap{-1};
  return cap;
}

/// The version of the explicitly versioned stages this CPU runs: 4 (x86-64-v4), 3 (x86-64-v3)
/// or 0 (the baseline), as the clones' resolver would pick, at most isa_level_cap().
inline int isa_level() {
#if defined(UAV_SGM_VERSIONS)
  static const int cpu = __builtin_cpu_supports("x86-64-v4")   ? 4
                         : __builtin_cpu_supports("x86-64-v3") ? 3
                                                               : 0;
  const int cap = isa_level_cap().load(std::memory_order_relaxed);
  return cap < 0 ? cpu : std::min(cap, cpu);
#else
  return 0;
#endif
}

inline int padded_lanes(int d) {
  return (d + kLanes - 1) / kLanes * kLanes;
}

}  // namespace uav::fallback::sgm
