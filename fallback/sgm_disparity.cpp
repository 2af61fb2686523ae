// sgm_disparity CPU fallback. Census codes of both images and their distances (bytes, once,
// over row bands); then two aggregation passes, one over the paths that come from the left
// and the top (rows top-down, columns left to right), one over the paths from the right and
// the bottom (rows bottom-up), concurrently on two threads; the pass that starts a row first
// writes its 16-bit sums into one volume, the second adds its own and runs the select stage
// and the left-right check on that row; then the 3x3 median.
// Vectors run over 16 disparity lanes (the aggregation over 32 8-bit ones where every L fits
// a byte: sgm_aggregate.cpp); lanes past D are held at a sentinel so that they never become
// a minimum.
#include "fallback/sgm_disparity.hpp"

#include <algorithm>
#include <cstring>
#include <functional>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "fallback/sgm_aggregate.hpp"
#include "fallback/sgm_lanes.hpp"
#include "fallback/simd_clones.hpp"
#include "util/parallel.hpp"
#include "util/trace.hpp"

namespace uav::fallback {

namespace {

using namespace sgm;

/// Pad lanes 0 (L of a pad lane is forced to the sentinel). The lanes the right image cannot
/// show keep the distance to its border column (`rev` replicates it).
inline void clear_pad_lanes(const SgmParams& p, int dp, std::uint8_t* o) {
  for (int k = p.num_disparities; k < dp; ++k) o[k] = 0;
}

/// Stage cost of one row: C(x, k) for all x, Dp lanes per pixel (bytes; lanes past D: 0). `rev`
/// holds the right row's codes reversed, rev[j] = codeR(clamp(W - 1 - m - j, 0, W - 1)),
/// so that lane k of pixel x reads rev[W - 1 - x + k], ascending.
__attribute__((always_inline)) inline void cost_row_body(const std::uint64_t* cl,
                                                         const std::uint64_t* rev, int width,
                                                         const SgmParams& p, int dp,
                                                         std::uint8_t* out) {
  const int d = p.num_disparities;
  for (int x = 0; x < width; ++x) {
    std::uint8_t* o = out + std::size_t(x) * dp;
    const std::uint64_t c = cl[x];
    const std::uint64_t* r = rev + (width - 1 - x);
    for (int k = 0; k < d; ++k) o[k] = std::uint8_t(__builtin_popcountll(c ^ r[k]));
    clear_pad_lanes(p, dp, o);
  }
}

#if defined(__x86_64__) && defined(UAV_SIMD_CLONES_ON)
__attribute__((target("arch=x86-64-v4,avx512vpopcntdq"))) void cost_row_vpopcnt(
    const std::uint64_t* cl, const std::uint64_t* rev, int width, const SgmParams& p, int dp,
    std::uint8_t* out) {
  cost_row_body(cl, rev, width, p, dp, out);
}
#endif

UAV_SGM_CLONES void cost_row_plain(const std::uint64_t* cl, const std::uint64_t* rev, int width,
                                   const SgmParams& p, int dp, std::uint8_t* out) {
  cost_row_body(cl, rev, width, p, dp, out);
}

#if defined(__x86_64__) && defined(UAV_SIMD_CLONES_ON)
/// popcount(c ^ r[i]) for i = 0..3, one per 64-bit lane: nibble lookups (PSHUFB), byte sums
/// (PSADBW).
__attribute__((target("avx2"))) inline __m256i distances4(__m256i c, const std::uint64_t* r,
                                                          __m256i lut, __m256i nibble) {
  const __m256i v = _mm256_xor_si256(c, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r)));
  const __m256i lo = _mm256_shuffle_epi8(lut, _mm256_and_si256(v, nibble));
  const __m256i hi = _mm256_shuffle_epi8(lut, _mm256_and_si256(_mm256_srli_epi16(v, 4), nibble));
  return _mm256_sad_epu8(_mm256_add_epi8(lo, hi), _mm256_setzero_si256());
}

/// AVX2: population counts of 64-bit lanes by nibble lookup (PSHUFB) and byte sums (PSADBW),
/// 16 lanes per step, gathered into 16 bytes: four groups of four lanes shifted into one
/// register (byte i of 64-bit lane j holds lane 4 i + j), their low words gathered, the 4 x 4
/// bytes transposed. The tail of D past a multiple of 16 as the plain body does it.
__attribute__((target("avx2"))) void cost_row_avx2(const std::uint64_t* cl,
                                                   const std::uint64_t* rev, int width,
                                                   const SgmParams& p, int dp, std::uint8_t* out) {
  const int d = p.num_disparities, full = d / kLanes * kLanes;
  const __m256i lut = _mm256_setr_epi8(0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4, 0, 1, 1, 2,
                                       1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4);
  const __m256i nibble = _mm256_set1_epi8(0x0f);
  const __m256i low_words = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
  const __m128i transpose = _mm_setr_epi8(0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15);
  for (int x = 0; x < width; ++x) {
    std::uint8_t* o = out + std::size_t(x) * dp;
    const std::uint64_t c = cl[x];
    const __m256i cv = _mm256_set1_epi64x(static_cast<long long>(c));
    const std::uint64_t* r = rev + (width - 1 - x);
    for (int k = 0; k < full; k += kLanes) {
      const __m256i t = _mm256_or_si256(
          _mm256_or_si256(distances4(cv, r + k, lut, nibble),
                          _mm256_slli_epi64(distances4(cv, r + k + 4, lut, nibble), 8)),
          _mm256_or_si256(_mm256_slli_epi64(distances4(cv, r + k + 8, lut, nibble), 16),
                          _mm256_slli_epi64(distances4(cv, r + k + 12, lut, nibble), 24)));
      const __m128i g = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(t, low_words));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(o + k), _mm_shuffle_epi8(g, transpose));
    }
    for (int k = full; k < d; ++k) o[k] = std::uint8_t(__builtin_popcountll(c ^ r[k]));
    clear_pad_lanes(p, dp, o);
  }
}

/// Nibble planes of the reversed right row: byte j of plane 2 b holds the low nibble of byte b
/// of rev[j], plane 2 b + 1 its high nibble (j = 0 .. n - 1, n a multiple of 16), for rows of
/// up to kNibbleCodes codes. A fixed stride makes each plane's offset an immediate in the
/// distance loop below; it is not a multiple of 4 KiB, so that the 16 planes' bytes of one
/// lane fall into different cache sets (a stride of 4096 made every load of a pixel compete
/// for one set and the loop slower than the one it replaced).
constexpr int kNibbleCodes = 4096, kNibbleStride = kNibbleCodes + 64;

__attribute__((target("avx2"))) void nibble_planes(const std::uint64_t* rev, int n,
                                                   std::uint8_t* planes) {
  // 16 codes a step: each 128-bit lane of in_i holds codes 2 i, 2 i + 1 (low) or 8 + 2 i,
  // 9 + 2 i (high); bytes grouped by index within lanes, then words and double words
  // interleaved across the four, so that u_i holds the bytes 2 i and 2 i + 1 of codes 0..15.
  const __m256i by_byte = _mm256_setr_epi8(0, 8, 1, 9, 2, 10, 3, 11, 4, 12, 5, 13, 6, 14, 7, 15, 0,
                                           8, 1, 9, 2, 10, 3, 11, 4, 12, 5, 13, 6, 14, 7, 15);
  const __m256i low = _mm256_set1_epi8(0x0f);
  for (int j = 0; j < n; j += 16) {
    __m256i in[4];
    for (int i = 0; i < 4; ++i) {
      const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(rev + j + 2 * i));
      const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(rev + j + 8 + 2 * i));
      in[i] =
          _mm256_shuffle_epi8(_mm256_inserti128_si256(_mm256_castsi128_si256(a), b, 1), by_byte);
    }
    const __m256i t0 = _mm256_unpacklo_epi16(in[0], in[1]),
                  t1 = _mm256_unpackhi_epi16(in[0], in[1]),
                  t2 = _mm256_unpacklo_epi16(in[2], in[3]),
                  t3 = _mm256_unpackhi_epi16(in[2], in[3]);
    const __m256i u[4] = {_mm256_unpacklo_epi32(t0, t2), _mm256_unpackhi_epi32(t0, t2),
                          _mm256_unpacklo_epi32(t1, t3), _mm256_unpackhi_epi32(t1, t3)};
    for (int i = 0; i < 4; ++i) {
      // Bytes 2 i (low 128 bits) and 2 i + 1 (high) of codes 0..15, in order.
      const __m256i v = _mm256_permute4x64_epi64(u[i], 0xd8);
      const __m256i lo = _mm256_and_si256(v, low);
      const __m256i hi = _mm256_and_si256(_mm256_srli_epi16(v, 4), low);
      std::uint8_t* q = planes + j;
      _mm_storeu_si128(reinterpret_cast<__m128i*>(q + (4 * i) * kNibbleStride),
                       _mm256_castsi256_si128(lo));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(q + (4 * i + 1) * kNibbleStride),
                       _mm256_castsi256_si128(hi));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(q + (4 * i + 2) * kNibbleStride),
                       _mm256_extracti128_si256(lo, 1));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(q + (4 * i + 3) * kNibbleStride),
                       _mm256_extracti128_si256(hi, 1));
    }
  }
}

/// Per plane g, the byte of a pixel's nibbles (see cost_row_nibbles) that plane g pairs with,
/// in all 32 lanes: the broadcasts below are one shuffle from memory each.
struct NibbleIndex {
  alignas(32) std::uint8_t v[16][32];
  constexpr NibbleIndex() : v{} {
    for (int g = 0; g < 16; ++g)
      for (int i = 0; i < 32; ++i) v[g][i] = std::uint8_t(g / 4 * 2 + g % 4 / 2 + 8 * (g % 2));
  }
};
constexpr NibbleIndex kNibbleIndex{};

/// Distances of 32 B lanes of one pixel from its code's nibbles `nib` (both 128-bit halves:
/// low nibbles of bytes 0..7, then the high ones) and the planes at its first lane: per plane
/// g one broadcast of the nibble it pairs with, then per block an XOR, a lookup and an add.
/// kHalfLast: the last block stores 16 lanes (the pixel's slot ends there).
template <int B, bool kHalfLast>
__attribute__((target("avx2"), always_inline)) inline void nibble_distances(
    __m256i nib, const std::uint8_t* index, const std::uint8_t* planes, __m256i lut,
    std::uint8_t* o) {
  __m256i acc[B];
  for (int b = 0; b < B; ++b) acc[b] = _mm256_setzero_si256();
#pragma GCC unroll 16
  for (int g = 0; g < 16; ++g) {
    const __m256i c = _mm256_shuffle_epi8(
        nib, _mm256_load_si256(reinterpret_cast<const __m256i*>(index + 32 * g)));
    const std::uint8_t* q = planes + g * kNibbleStride;
#pragma GCC unroll 4
    for (int b = 0; b < B; ++b) {
      const __m256i r = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(q + 32 * b));
      acc[b] = _mm256_add_epi8(acc[b], _mm256_shuffle_epi8(lut, _mm256_xor_si256(r, c)));
      // Kept in a register as it is summed: the compiler would otherwise take every lookup
      // first and spill them to the stack before it adds them up.
      asm("" : "+x"(acc[b]));
    }
  }
  for (int b = 0; b < (kHalfLast ? B - 1 : B); ++b)
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(o + 32 * b), acc[b]);
  if (kHalfLast)
    _mm_storeu_si128(reinterpret_cast<__m128i*>(o + 32 * (B - 1)),
                     _mm256_castsi256_si128(acc[B - 1]));
}

/// The distances of every pixel of a row: `groups` steps of 4 blocks of 32 lanes, then R
/// blocks (the last of 16 lanes when kHalf).
template <int R, bool kHalf>
__attribute__((target("avx2"))) void nibble_row(const std::uint64_t* cl, const std::uint8_t* planes,
                                                int width, int groups, int dp, std::uint8_t* out) {
  const __m256i lut = _mm256_setr_epi8(0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4, 0, 1, 1, 2,
                                       1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4);
  const __m128i low = _mm_set1_epi8(0x0f);
  // The table's address made opaque: the compiler would otherwise build its 16 constants
  // with broadcasts and keep them on the stack; from memory each is a shuffle's operand.
  const std::uint8_t* index = &kNibbleIndex.v[0][0];
  asm("" : "+r"(index));
  for (int x = 0; x < width; ++x) {
    std::uint8_t* o = out + std::size_t(x) * dp;
    const __m128i c = _mm_cvtsi64_si128(static_cast<long long>(cl[x]));
    const __m256i nib = _mm256_broadcastsi128_si256(
        _mm_unpacklo_epi64(_mm_and_si128(c, low), _mm_and_si128(_mm_srli_epi16(c, 4), low)));
    const std::uint8_t* q = planes + (width - 1 - x);
    for (int g = 0; g < groups; ++g)
      nibble_distances<4, false>(nib, index, q + 128 * g, lut, o + 128 * g);
    if (R > 0) nibble_distances<R, kHalf>(nib, index, q + 128 * groups, lut, o + 128 * groups);
  }
}

/// AVX2 on nibble planes (rows up to kNibbleCodes codes): C(x, k) = sum over the 16 nibbles
/// of popcount(nibble of cl[x] ^ nibble of rev[W - 1 - x + k]), 32 lanes per vector, the
/// planes built once per row; pad lanes are cleared after, where D is not a multiple of 16.
__attribute__((target("avx2"))) void cost_row_nibbles(const std::uint64_t* cl,
                                                      const std::uint64_t* rev, int width,
                                                      const SgmParams& p, int dp,
                                                      std::uint8_t* out) {
  thread_local std::vector<std::uint8_t> planes_kept;
  planes_kept.resize(std::size_t(16) * kNibbleStride);
  nibble_planes(rev, (width + dp + 15) / 16 * 16, planes_kept.data());
  const int blocks = (dp + 31) / 32;
  const bool half = dp % 32 != 0;
  const int r = half ? (blocks - 1) % 4 + 1 : blocks % 4, groups = (blocks - r) / 4;
  using Row = void (*)(const std::uint64_t*, const std::uint8_t*, int, int, int, std::uint8_t*);
  static constexpr Row rows[2][5] = {
      {nibble_row<0, false>, nibble_row<1, false>, nibble_row<2, false>, nibble_row<3, false>,
       nibble_row<4, false>},
      {nibble_row<0, true>, nibble_row<1, true>, nibble_row<2, true>, nibble_row<3, true>,
       nibble_row<4, true>}};
  rows[half][r](cl, planes_kept.data(), width, groups, dp, out);
  // Lanes out of view keep the distance to the border column (rev replicates it); pad lanes 0.
  if (p.num_disparities != dp)
    for (int x = 0; x < width; ++x) clear_pad_lanes(p, dp, out + std::size_t(x) * dp);
}

#endif

/// The census distances: AVX-512 VPOPCNTDQ, else AVX2 nibble lookups, else POPCNT per lane.
void cost_row(const std::uint64_t* cl, const std::uint64_t* rev, int width, const SgmParams& p,
              int dp, std::uint8_t* out) {
#if defined(__x86_64__) && defined(UAV_SIMD_CLONES_ON)
  static const bool vpopcnt = __builtin_cpu_supports("avx512vpopcntdq");
  if (vpopcnt) return cost_row_vpopcnt(cl, rev, width, p, dp, out);
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2 && width + dp + 32 <= kNibbleCodes) return cost_row_nibbles(cl, rev, width, p, dp, out);
  if (avx2) return cost_row_avx2(cl, rev, width, p, dp, out);
#endif
  cost_row_plain(cl, rev, width, p, dp, out);
}

/// Stage cost of rows [y0, y1): C(x, y, k) as bytes (each <= 63), W x Dp per row, into
/// `costs`; computed once and read by both halves of the paths.
void cost_rows(const std::uint64_t* cl, const std::uint64_t* cr, int w, const SgmParams& p,
               std::uint8_t* costs, int y0, int y1) {
  const int dp = padded_lanes(p.num_disparities);
  thread_local std::vector<std::uint64_t> rev;
  const int n = (w + dp + 15) / 16 * 16;  // whole steps of 16 for the nibble planes
  rev.resize(std::size_t(n));
  for (int y = y0; y < y1; ++y) {
    const std::uint64_t* right_row = cr + std::size_t(y) * w;
    for (int j = 0; j < n; ++j) {
      const int xr = w - 1 - p.min_disparity - j;
      rev[std::size_t(j)] = right_row[std::clamp(xr, 0, w - 1)];
    }
    cost_row(cl + std::size_t(y) * w, rev.data(), w, p, dp, costs + std::size_t(y) * w * dp);
  }
}

inline void sort2(s16& a, s16& b) {
  const s16 lo = a < b ? a : b, hi = a < b ? b : a;
  a = lo;
  b = hi;
}
inline void sort2(short& a, short& b) {
  const short lo = std::min(a, b), hi = std::max(a, b);
  a = lo;
  b = hi;
}

/// Median of nine by the classic 19-exchange network.
template <class T>
T median9(T v[9]) {
  sort2(v[1], v[2]);
  sort2(v[4], v[5]);
  sort2(v[7], v[8]);
  sort2(v[0], v[1]);
  sort2(v[3], v[4]);
  sort2(v[6], v[7]);
  sort2(v[1], v[2]);
  sort2(v[4], v[5]);
  sort2(v[7], v[8]);
  sort2(v[0], v[3]);
  sort2(v[5], v[8]);
  sort2(v[4], v[7]);
  sort2(v[3], v[6]);
  sort2(v[1], v[4]);
  sort2(v[2], v[5]);
  sort2(v[4], v[7]);
  sort2(v[4], v[2]);
  sort2(v[6], v[4]);
  sort2(v[4], v[2]);
  return v[4];
}

}  // namespace

/// codes[x] = (plane 0 .. plane 7 of pixel x as the bytes of a 64-bit word, plane 0 the top
/// one) >> shift: an 8 x 16 byte transpose per 16 pixels.
inline void census_codes_from_planes(const std::uint8_t* planes, int w, int shift,
                                     std::uint64_t* codes) {
  typedef std::uint8_t v16u8 __attribute__((vector_size(16)));
  typedef std::uint16_t v8u16 __attribute__((vector_size(16)));
  typedef std::uint32_t v4u32 __attribute__((vector_size(16)));
  typedef std::uint64_t v2u64 __attribute__((vector_size(16)));
  auto bytes = [&](int g, int x) {
    v16u8 v;
    std::memcpy(&v, planes + std::size_t(g) * w + x, sizeof v);
    return v;
  };
  int x = 0;
  for (; x + 16 <= w; x += 16) {
    // Level 1: pairs (plane 7 - 2i low, plane 6 - 2i high) of pixels 0-7 and 8-15.
    v8u16 pair[4][2];
    for (int i = 0; i < 4; ++i) {
      const v16u8 lo = bytes(7 - 2 * i, x), hi = bytes(6 - 2 * i, x);
      const v16u8 a =
          __builtin_shuffle(lo, hi, v16u8{0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23});
      const v16u8 b = __builtin_shuffle(
          lo, hi, v16u8{8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31});
      std::memcpy(&pair[i][0], &a, sizeof a);
      std::memcpy(&pair[i][1], &b, sizeof b);
    }
    for (int half = 0; half < 2; ++half) {
      // Level 2: quads (planes 7..4 and 3..0) of pixels 4 at a time.
      v4u32 quad[2][2];
      for (int i = 0; i < 2; ++i) {
        const v8u16 lo = pair[2 * i][half], hi = pair[2 * i + 1][half];
        const v8u16 a = __builtin_shuffle(lo, hi, v8u16{0, 8, 1, 9, 2, 10, 3, 11});
        const v8u16 b = __builtin_shuffle(lo, hi, v8u16{4, 12, 5, 13, 6, 14, 7, 15});
        std::memcpy(&quad[i][0], &a, sizeof a);
        std::memcpy(&quad[i][1], &b, sizeof b);
      }
      // Level 3: the eight planes of 2 pixels at a time.
      for (int q = 0; q < 2; ++q) {
        const v4u32 lo = quad[0][q], hi = quad[1][q];
        const v4u32 a = __builtin_shuffle(lo, hi, v4u32{0, 4, 1, 5});
        const v4u32 b = __builtin_shuffle(lo, hi, v4u32{2, 6, 3, 7});
        v2u64 c0, c1;
        std::memcpy(&c0, &a, sizeof a);
        std::memcpy(&c1, &b, sizeof b);
        c0 >>= shift;
        c1 >>= shift;
        std::uint64_t* o = codes + x + 8 * half + 4 * q;
        std::memcpy(o, &c0, sizeof c0);
        std::memcpy(o + 2, &c1, sizeof c1);
      }
    }
  }
  for (; x < w; ++x) {
    std::uint64_t c = 0;
    for (int g = 0; g < 8; ++g) c = (c << 8) | planes[std::size_t(g) * w + x];
    codes[x] = c >> shift;
  }
}

UAV_SGM_CLONES void sgm_disparity_census(const cv::Mat& img, const SgmParams& p,
                                         std::uint64_t* codes, int y0, int y1) {
  const int w = img.cols, h = img.rows, rw = (p.census_width - 1) / 2,
            rh = (p.census_height - 1) / 2, pw = w + 2 * rw, t = p.census_threshold;
  const std::size_t width = std::size_t(w);
  std::vector<std::uint8_t> padded(std::size_t(2 * rh + 1) * pw), lowered(width), planes(8 * width);
  for (int y = y0; y < y1; ++y) {
    for (int j = 0; j <= 2 * rh; ++j) {  // window rows, replicated at the borders
      const std::uint8_t* r = img.ptr<std::uint8_t>(std::clamp(y + j - rh, 0, h - 1));
      std::uint8_t* q = padded.data() + std::size_t(j) * pw;
      std::fill_n(q, rw, r[0]);
      std::copy(r, r + w, q + rw);
      std::fill_n(q + rw + w, rw, r[w - 1]);
    }
    const std::uint8_t* centre = img.ptr<std::uint8_t>(y);
    // Bits in byte planes first (32 pixels per AVX2 step): q + t < c  <=>  q < c -sat t.
    for (int x = 0; x < w; ++x) lowered[std::size_t(x)] = std::uint8_t(std::max(0, centre[x] - t));
    // No zeroing per row: a used plane's byte is shifted left 8 times in all (the last plane's
    // spare shift below included), so the previous row's bits leave it; unused planes stay 0
    // from the allocation.
    int plane = 0, in_plane = 0;
    for (int j = 0; j <= 2 * rh; ++j)
      for (int i = 0; i <= 2 * rw; ++i) {
        if (j == rh && i == rw) continue;
        const std::uint8_t* q = padded.data() + std::size_t(j) * pw + i;
        const std::uint8_t* c = lowered.data();
        std::uint8_t* b = planes.data() + std::size_t(plane) * w;
        for (int x = 0; x < w; ++x) b[x] = std::uint8_t((b[x] << 1) | (q[x] < c[x]));
        if (++in_plane == 8) {
          ++plane;
          in_plane = 0;
        }
      }
    // Then the 64-bit codes: the first offset's bit is the most significant used one. The
    // planes' bytes side by side (plane 0 the top byte, unused planes 0), the last used plane
    // shifted up to the top of its byte, all shifted down by 64 - nbits.
    std::uint64_t* out = codes + std::size_t(y) * w;
    const int nbits = p.census_width * p.census_height - 1;
    if (nbits == 0) {
      std::fill_n(out, w, std::uint64_t(0));
      continue;
    }
    if (const int spare = 8 * ((nbits + 7) / 8) - nbits) {
      std::uint8_t* b = planes.data() + std::size_t((nbits - 1) / 8) * w;
      for (int x = 0; x < w; ++x) b[x] = std::uint8_t(b[x] << spare);
    }
    census_codes_from_planes(planes.data(), w, 64 - nbits, out);
  }
}

void sgm_disparity_median(const cv::Mat& src, cv::Mat& dst, int y0, int y1) {
  const int w = src.cols, h = src.rows;
  for (int y = y0; y < y1; ++y) {
    const short* s = src.ptr<short>(y);
    short* d = dst.ptr<short>(y);
    if (y == 0 || y == h - 1 || w < 3) {
      std::copy(s, s + w, d);
      continue;
    }
    const short* a = src.ptr<short>(y - 1);
    const short* b = src.ptr<short>(y + 1);
    d[0] = s[0];
    d[w - 1] = s[w - 1];
    int x = 1;
    for (; x + kLanes <= w - 1; x += kLanes) {
      s16 v[9];
      const short* r[3] = {a, s, b};
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) std::memcpy(&v[j * 3 + i], r[j] + x - 1 + i, sizeof(s16));
      const s16 m = median9(v);
      std::memcpy(d + x, &m, sizeof m);
    }
    for (; x < w - 1; ++x) {
      short v[9] = {a[x - 1], a[x], a[x + 1], s[x - 1], s[x], s[x + 1], b[x - 1], b[x], b[x + 1]};
      d[x] = median9(v);
    }
  }
}

void sgm_disparity(const cv::Mat& left, const cv::Mat& right, cv::Mat& disparity,
                   const SgmParams& p) {
  const int w = left.cols, h = left.rows, dp = padded_lanes(p.num_disparities);
  const std::size_t n = std::size_t(w) * h;
  // Kept between calls on this thread: fresh pages of the sum volumes cost more than a
  // small frame's whole aggregation.
  thread_local std::vector<std::uint64_t> kept_cl, kept_cr;
  thread_local std::vector<u16> kept_parked;
  thread_local std::vector<std::uint8_t> kept_costs;
  thread_local cv::Mat kept_raw;
  std::vector<std::uint64_t>&cl = kept_cl, &cr = kept_cr;
  std::vector<u16>& parked = kept_parked;
  cl.resize(n);
  cr.resize(n);
  parked.resize(n * dp);
  const int threads = util::thread_budget();
  // Bands of a few rows: a thread busy elsewhere when a stage starts (the pipeline plans its
  // segment fill beside the matching) joins it where it is instead of leaving its half idle.
  const int census_bands = n < 16384 ? 1 : std::min(4 * threads, h);
  util::parallel_bands(h, census_bands, [&](int y0, int y1) {
    const util::TraceSpan span("sgm.census");
    sgm_disparity_census(left, p, cl.data(), y0, y1);
    sgm_disparity_census(right, p, cr.data(), y0, y1);
  });
  // The census distances once, over row bands on every thread; both halves read them.
  std::vector<std::uint8_t>& costs = kept_costs;
  costs.resize(n * dp + 32);  // 8-bit steps read 32 lanes: the last pixel's reach past Dp
  util::parallel_bands(h, census_bands, [&](int y0, int y1) {
    const util::TraceSpan span("sgm.costs");
    cost_rows(cl.data(), cr.data(), w, p, costs.data(), y0, y1);
  });
  cv::Mat& raw = kept_raw;
  if (p.median)
    raw.create(h, w, CV_16SC1);
  else
    raw = disparity;
  RowMeeting meeting(&parked, h, std::size_t(w) * dp, [&](int y, const u16* mine, u16* parked_row) {
    // The parked row takes the sums in place.
    const util::TraceSpan span("sgm.select");
    sgm_disparity_select(mine, parked_row, w, p, parked_row, raw.ptr<short>(y));
  });
  util::parallel_bands(2, std::min(threads, 2), [&](int i0, int i1) {
    const util::TraceSpan span("sgm.aggregate");
    for (int i = i0; i < i1; ++i) aggregate_half(left, costs.data(), p, i == 0, meeting);
  });
  if (p.median)
    util::parallel_bands(h, std::min(threads, h), [&](int y0, int y1) {
      const util::TraceSpan span("sgm.median");
      sgm_disparity_median(raw, disparity, y0, y1);
    });
  // The volume of a large frame is not kept (1280x720 with 256 disparities: 0.47 GB).
  if (parked.size() * sizeof(u16) > (std::size_t(128) << 20)) std::vector<u16>().swap(parked);
  if (costs.size() > (std::size_t(128) << 20)) std::vector<std::uint8_t>().swap(costs);
}

}  // namespace uav::fallback
