// Stages select and lr of the SGM fallback (sgm_disparity.hpp): per row, the winner of each
// pixel's summed costs, its uniqueness and sub-pixel step, and the right view's winners for
// the left-right check. Compiled for each count of 16-lane vectors (1..16: D <= 256), so that
// the lane loops are unrolled, and in explicit x86-64-v4, v3 and baseline versions.
#include <algorithm>
#include <cstring>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "fallback/sgm_disparity.hpp"
#include "fallback/sgm_lanes.hpp"
#include "fallback/subpixel.hpp"

namespace uav::fallback {

namespace {

using namespace sgm;

/// The select reads sums as signed 16-bit lanes: every real sum is at most 32512 (8 paths of
/// 64 + 4000), so its compares are single signed ones (AVX2 has no unsigned 16-bit compare);
/// lanes out of play hold kNone, above every real sum.
constexpr short kNone = 0x7fff;

/// min over the 16 positions of (vm << 16 | vi): the smallest sum in the high half, the
/// smallest lane holding it in the low one.
inline std::uint32_t smallest_sum_lane(s16 vm, s16 vi) {
  typedef std::uint32_t v8u32 __attribute__((vector_size(32)));
  // Interleaved within each 128-bit half (one unpack each): lane i low, its sum high.
  const s16 lo =
      __builtin_shuffle(vi, vm, s16{0, 16, 1, 17, 2, 18, 3, 19, 8, 24, 9, 25, 10, 26, 11, 27});
  const s16 hi =
      __builtin_shuffle(vi, vm, s16{4, 20, 5, 21, 6, 22, 7, 23, 12, 28, 13, 29, 14, 30, 15, 31});
  v8u32 a, b;
  std::memcpy(&a, &lo, sizeof a);
  std::memcpy(&b, &hi, sizeof b);
  auto m = [](v8u32 x, v8u32 y) { return x < y ? x : y; };
  v8u32 k = m(a, b);
  k = m(k, __builtin_shuffle(k, v8u32{4, 5, 6, 7, 0, 1, 2, 3}));
  k = m(k, __builtin_shuffle(k, v8u32{2, 3, 0, 1, 6, 7, 4, 5}));
  k = m(k, __builtin_shuffle(k, v8u32{1, 0, 3, 2, 5, 4, 7, 6}));
  return k[0];
}

/// The smallest of 16 sums (each 0..kNone): shuffle-and-min steps.
struct SumMinButterfly {
  static int smallest(s16 v) { return hmin(v); }
};

#if defined(UAV_SGM_VERSIONS)
/// The same by PHMINPOSUW (SSE4.1) on the two halves' minimum (sums are not negative, so the
/// unsigned minimum is the signed one). Only the AVX2 and AVX-512 versions use it.
struct SumMinMinpos {
  __attribute__((target("avx2"))) static int smallest(s16 v) {
    __m256i a;
    std::memcpy(&a, &v, sizeof a);
    const __m128i m = _mm_min_epu16(_mm256_castsi256_si128(a), _mm256_extracti128_si256(a, 1));
    return _mm_cvtsi128_si32(_mm_minpos_epu16(m)) & 0xffff;
  }
};
#endif

/// One row with NV vectors of 16 lanes per pixel (Dp = 16 NV).
template <int NV, class SumMin>
__attribute__((always_inline)) inline void select_row(const std::uint16_t* fw,
                                                      const std::uint16_t* bw, int width,
                                                      const SgmParams& params, std::uint16_t* sums,
                                                      short* out) {
  // A copy the stores below cannot alias: its fields stay in registers over the pixels.
  const SgmParams p = params;
  constexpr int nv = NV, dp = NV * kLanes;
  const int d = p.num_disparities;
  const short invalid = sgm_invalid(p);
  s16 lane_idx;
  for (int i = 0; i < kLanes; ++i) lane_idx[i] = short(i);
  const s16 none = s16{} + kNone;
  auto vmins = [](s16 a, s16 b) { return a < b ? a : b; };
  auto vmaxs = [](s16 a, s16 b) { return a < b ? b : a; };
  // Right view: the key sum << 16 | lane of right pixel xr's smallest sum at q0 - xr, q0 =
  // W - 1 - m, so that the lanes k..k+15 of one left pixel (right pixels xr descending) are
  // ascending in memory. A key's minimum is the smallest sum, among equal sums the smallest
  // lane. Lanes that reach outside the image hold kNone and take no real right pixel's place.
  typedef std::uint32_t v8u32 __attribute__((vector_size(32)));
  thread_local std::vector<std::uint32_t> rkey;
  thread_local std::vector<int> best;
  const int q0 = width - 1 - p.min_disparity;
  rkey.assign(std::size_t(width + dp), std::uint32_t(kNone) << 16 | std::uint32_t(kNone));
  best.assign(std::size_t(width), -1);
  thread_local std::vector<u16> pad_lanes;  // all ones in the lanes past D, 0 below
  pad_lanes.assign(std::size_t(dp), 0);
  std::fill(pad_lanes.begin() + d, pad_lanes.end(), u16(0xffff));
  for (int x = 0; x < width; ++x) {
    u16* s = sums + std::size_t(x) * dp;
    const std::size_t at = std::size_t(x) * dp;
    const SgmLanes lanes = sgm_valid_lanes(x, width, p);
    out[x] = invalid;
    if (lanes.lo > lanes.hi) {
      std::fill_n(s, dp, u16(kNone));  // no valid lane: no right pixel takes part
      continue;
    }
    // One pass: sums of the valid lanes (the others read kNone), and per vector position
    // the smallest sum with its first lane (vm, vi) and the smallest of the others (vs:
    // min(vs, max(vm, v)) is the old vm where v is below it, else min(vs, v)). Away from the
    // image's ends every lane below D is valid and only the pad lanes need forcing.
    s16 vm = none, vi = none, vs = none;
    auto take = [&](s16 v, s16 idx) {
      const s16 lt = v < vm;
      vs = vmins(vs, vmaxs(vm, v));
      vm = vmins(vm, v);
      vi = lt ? idx : vi;
    };
    // Every lane valid: pad lanes (none where D is a multiple of 16) read kNone.
    auto all_valid = [&](auto pad) {
#pragma GCC unroll 16
      for (int j = 0; j < nv; ++j) {
        const int o = j * kLanes;
        const s16 sum = load<s16>(fw + at + o) + load<s16>(bw + at + o);
        const s16 v = decltype(pad)::value ? (load<s16>(pad_lanes.data() + o) ? none : sum) : sum;
        store(s + o, v);
        take(v, lane_idx + short(o));
      }
    };
    if (lanes.lo == 0 && lanes.hi == d - 1) {
      if (d == dp)
        all_valid(std::false_type{});
      else
        all_valid(std::true_type{});
    } else {
      const s16 lo = s16{} + short(lanes.lo), hi = s16{} + short(lanes.hi);
#pragma GCC unroll 16
      for (int j = 0; j < nv; ++j) {
        const int o = j * kLanes;
        const s16 idx = lane_idx + short(o);
        const s16 keep = (idx >= lo) & (idx <= hi);
        const s16 v = keep ? load<s16>(fw + at + o) + load<s16>(bw + at + o) : none;
        store(s + o, v);
        take(v, idx);
      }
    }
    // The smallest sum and, among its positions, the smallest lane: one reduction of 32-bit
    // keys sum << 16 | lane (both are below 0x8000).
    const std::uint32_t key = smallest_sum_lane(vm, vi);
    const short sb = short(key >> 16);
    const int kb = int(key & 0xffff);
    if (sgm_beside_out_of_view(kb, lanes, p)) continue;
    if (p.uniqueness_ratio > 0) {
      // The smallest sum outside kb-1 .. kb+1: per vector position at most one of those
      // lanes, so its smallest other sum where its first smallest is one of them. A lane is
      // one of them where vi - (kb - 1), as an unsigned 16-bit value, is at most 2 (kNone
      // never is).
      v16 from;
      std::memcpy(&from, &vi, sizeof from);
      from -= u16(kb - 1);  // wraps as unsigned (a signed lane would overflow at kNone)
      const s16 excluded = from <= u16(2);
      const int s2 = SumMin::smallest(excluded ? vs : vm);
      if (s2 != kNone && 100 * s2 <= (100 + p.uniqueness_ratio) * sb) continue;
    }
    best[std::size_t(x)] = kb;
    const int disp16 = (p.min_disparity + kb) * 16;
    out[x] = short(!p.subpixel || kb == lanes.lo || kb == lanes.hi
                       ? disp16
                       : disp16 + subpixel_offset_small(s[kb - 1], sb, s[kb + 1]));
  }
  if (p.lr_max_diff < 0) return;
  // Right view: lanes k..k+15 of pixel x are right pixels xr = x - m - k - i, at q0 - xr =
  // W - 1 - x + k + i ascending. Pixels are visited 16 apart (x, x + 16, ...: the window of
  // block j of x + 16 is the one of block j - 1 of x, so every reload is of a whole earlier
  // store); the keys keep the smallest lane among equal sums whatever the order.
  auto vminu = [](v8u32 a, v8u32 b) { return a < b ? a : b; };
  auto load_keys = [](const std::uint32_t* q) {
    v8u32 v;
    std::memcpy(&v, q, sizeof v);
    return v;
  };
  auto store_keys = [](std::uint32_t* q, v8u32 v) { std::memcpy(q, &v, sizeof v); };
  for (int x0 = 0; x0 < kLanes; ++x0)
    for (int x = x0; x < width; x += kLanes) {
      const u16* s = sums + std::size_t(x) * dp;
      std::uint32_t* q = rkey.data() + std::size_t(width - 1 - x);
#pragma GCC unroll 16
      for (int j = 0; j < nv; ++j) {
        const s16 idx = lane_idx + short(j * kLanes);
        const s16 v = load<s16>(s + j * kLanes);
        // Lane i's key (sum high, lane low) in 32-bit lane i of the pair (lo: 0-7, hi: 8-15).
        const s16 lo =
            __builtin_shuffle(idx, v, s16{0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23});
        const s16 hi = __builtin_shuffle(
            idx, v, s16{8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31});
        v8u32 klo, khi;
        std::memcpy(&klo, &lo, sizeof klo);
        std::memcpy(&khi, &hi, sizeof khi);
        std::uint32_t* qj = q + j * kLanes;
        store_keys(qj, vminu(klo, load_keys(qj)));
        store_keys(qj + 8, vminu(khi, load_keys(qj + 8)));
      }
    }
  for (int x = 0; x < width; ++x) {
    const int kb = best[std::size_t(x)];
    if (kb < 0) continue;
    const int xr = x - p.min_disparity - kb;
    const int right_lane = int(rkey[std::size_t(q0 - xr)] & 0xffff);
    if (std::abs(kb - right_lane) > p.lr_max_diff) out[x] = invalid;
  }
}

using SelectRow = void (*)(const std::uint16_t*, const std::uint16_t*, int, const SgmParams&,
                           std::uint16_t*, short*);

/// select_row compiled for one instruction set: the baseline, x86-64-v3 (AVX2) or x86-64-v4
/// (AVX-512); integer only, so every version gives the same disparities.
struct SelectBaseline {
  template <int NV>
  static void run(const std::uint16_t* fw, const std::uint16_t* bw, int width, const SgmParams& p,
                  std::uint16_t* sums, short* out) {
    select_row<NV, SumMinButterfly>(fw, bw, width, p, sums, out);
  }
};
#if defined(UAV_SGM_VERSIONS)
struct SelectV3 {
  template <int NV>
  __attribute__((target("arch=x86-64-v3"))) static void run(const std::uint16_t* fw,
                                                            const std::uint16_t* bw, int width,
                                                            const SgmParams& p, std::uint16_t* sums,
                                                            short* out) {
    select_row<NV, SumMinMinpos>(fw, bw, width, p, sums, out);
  }
};
struct SelectV4 {
  template <int NV>
  __attribute__((target("arch=x86-64-v4"))) static void run(const std::uint16_t* fw,
                                                            const std::uint16_t* bw, int width,
                                                            const SgmParams& p, std::uint16_t* sums,
                                                            short* out) {
    select_row<NV, SumMinMinpos>(fw, bw, width, p, sums, out);
  }
};
#endif

/// The version for nv vectors of 16 lanes (1..16).
template <class Isa, int... I>
SelectRow select_for(int nv, std::integer_sequence<int, I...>) {
  static constexpr SelectRow kRows[] = {Isa::template run<I + 1>...};
  return kRows[nv - 1];
}

SelectRow select_for_cpu(int nv) {
  const auto counts = std::make_integer_sequence<int, 16>{};
#if defined(UAV_SGM_VERSIONS)
  if (isa_level() == 4) return select_for<SelectV4>(nv, counts);
  if (isa_level() == 3) return select_for<SelectV3>(nv, counts);
#endif
  return select_for<SelectBaseline>(nv, counts);
}

}  // namespace

void sgm_disparity_select(const std::uint16_t* fw, const std::uint16_t* bw, int width,
                          const SgmParams& p, std::uint16_t* sums, short* out) {
  select_for_cpu(padded_lanes(p.num_disparities) / kLanes)(fw, bw, width, p, sums, out);
}

}  // namespace uav::fallback
