// Stage aggregate of the SGM fallback (sgm_aggregate.hpp): the path recurrence on 16 or 32
// disparity lanes per vector.
#include "fallback/sgm_aggregate.hpp"

#include <algorithm>
#include <array>
#include <type_traits>

#include "fallback/sgm_disparity.hpp"
#include "fallback/sgm_lanes.hpp"

#if defined(UAV_SGM_VERSIONS)
#include <immintrin.h>
#endif

namespace uav::fallback::sgm {

namespace {

/// The lanes of one path step: 16-bit (any P1, P2) or, where every L fits a byte, 8-bit with
/// twice the lanes per vector. Both give the same L, sums and minima (a lane's L is at most
/// C + P2 <= 64 + P2, and the sentinel sits above it: see Lanes8).
struct Lanes16 {
  using T = u16;
  using V = v16;
  static constexpr int kN = kLanes;
  static V down() { return V{15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30}; }
  static V up() { return V{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16}; }
  static T sentinel(int /*p1*/) { return kBig; }
  static T clamp(int v) { return T(v); }  // mprev + P2 <= 8064: no clamp needed
  static V load(const T* p) { return sgm::load(p); }
  static V load_cost(const std::uint8_t* p) { return load_widen(p); }
  static void store(T* p, V v) { sgm::store(p, v); }
  static T hmin(V v) { return sgm::hmin(v); }
  /// sum[0..16) += l.
  static void add_sum(v16& s0, v16& /*s1*/, V l) { s0 += l; }
  static void sums_in_order(v16& /*s0*/, v16& /*s1*/) {}
};

typedef std::uint8_t v8x32 __attribute__((vector_size(32)));

/// 8-bit lanes, used when P1 + P2 + 64 <= 255: real L <= 64 + P2; the sentinel 255 - P1 is
/// at least that (so it is never a minimum), and a sentinel + P1 does not wrap.
struct Lanes8 {
  using T = std::uint8_t;
  using V = v8x32;
  static constexpr int kN = 32;
  static V down() {
    return V{31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46,
             47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62};
  }
  static V up() {
    return V{1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13, 14, 15, 16,
             17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32};
  }
  static T sentinel(int p1) { return T(255 - p1); }
  static T clamp(int v) { return T(std::min(v, 255)); }  // min with L <= 64 + P2 < 255: exact
  static V load(const T* p) {
    V v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  static void store(T* p, V v) { std::memcpy(p, &v, sizeof v); }
  static V load_cost(const std::uint8_t* p) { return load(p); }
  static T hmin(V v) { return hmin_all(v)[0]; }
  /// The smallest lane in every lane (XOR butterflies).
  static V hmin_all(V v) {
    auto m = [](V a, V b) { return a < b ? a : b; };
    v = m(v,
          __builtin_shuffle(v, V{16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31,
                                 0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13, 14, 15}));
    v = m(v,
          __builtin_shuffle(v, V{8,  9,  10, 11, 12, 13, 14, 15, 0,  1,  2,  3,  4,  5,  6,  7,
                                 24, 25, 26, 27, 28, 29, 30, 31, 16, 17, 18, 19, 20, 21, 22, 23}));
    v = m(v,
          __builtin_shuffle(v, V{4,  5,  6,  7,  0,  1,  2,  3,  12, 13, 14, 15, 8,  9,  10, 11,
                                 20, 21, 22, 23, 16, 17, 18, 19, 28, 29, 30, 31, 24, 25, 26, 27}));
    v = m(v,
          __builtin_shuffle(v, V{2,  3,  0,  1,  6,  7,  4,  5,  10, 11, 8,  9,  14, 15, 12, 13,
                                 18, 19, 16, 17, 22, 23, 20, 21, 26, 27, 24, 25, 30, 31, 28, 29}));
    v = m(v,
          __builtin_shuffle(v, V{1,  0,  3,  2,  5,  4,  7,  6,  9,  8,  11, 10, 13, 12, 15, 14,
                                 17, 16, 19, 18, 21, 20, 23, 22, 25, 24, 27, 26, 29, 28, 31, 30}));
    return v;
  }
  /// s0, s1 += l widened to 16 bits (in the order sums_in_order undoes).
  static void add_sum(v16& s0, v16& s1, V l) {
    // Widened by interleaving with zeros within each 128-bit half (one unpack each): s0 holds
    // lanes 0..7 and 16..23, s1 8..15 and 24..31, until sums_in_order.
    const V z = {};
    const V a =
        __builtin_shuffle(l, z, V{0,  32, 1,  32, 2,  32, 3,  32, 4,  32, 5,  32, 6,  32, 7,  32,
                                  16, 32, 17, 32, 18, 32, 19, 32, 20, 32, 21, 32, 22, 32, 23, 32});
    const V b =
        __builtin_shuffle(l, z, V{8,  32, 9,  32, 10, 32, 11, 32, 12, 32, 13, 32, 14, 32, 15, 32,
                                  24, 32, 25, 32, 26, 32, 27, 32, 28, 32, 29, 32, 30, 32, 31, 32});
    v16 wa, wb;
    std::memcpy(&wa, &a, sizeof wa);
    std::memcpy(&wb, &b, sizeof wb);
    s0 += wa;
    s1 += wb;
  }
  /// Lanes 0..15 into s0 and 16..31 into s1 again.
  static void sums_in_order(v16& s0, v16& s1) {
    const v16 lo =
        __builtin_shuffle(s0, s1, v16{0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23});
    const v16 hi = __builtin_shuffle(
        s0, s1, v16{8, 9, 10, 11, 12, 13, 14, 15, 24, 25, 26, 27, 28, 29, 30, 31});
    s0 = lo;
    s1 = hi;
  }
};

/// One pixel of NP paths: out[i] = L_i(p, .) from prev[i] = L_i(p - r_i, .) (lane 0; lanes -1
/// and Dp readable, sentinels) with minimum mprev[i]; sum = sum_i out[i] (16-bit, the first
/// `sum_lanes` lanes); mout[i] = min out[i]. `pad` is all ones in the lanes past D, where L is
/// forced to the sentinel.
template <class K, int NP>
inline void pixel_paths(const typename K::T* const* prev, const typename K::T* mprev,
                        const std::uint8_t* cost, typename K::T p1, const int* p2e,
                        typename K::T* const* out, typename K::T* mout, u16* sum, int nv,
                        int sum_lanes, const typename K::T* pad, typename K::T sentinel) {
  using V = typename K::V;
  using T = typename K::T;
  constexpr int kN = K::kN;
  auto vmin = [](V a, V b) { return a < b ? a : b; };
  V sent;
  for (int k = 0; k < kN; ++k) sent[k] = sentinel;
  V mins[NP];
  for (int i = 0; i < NP; ++i) mins[i] = sent;
  // Lanes k-1 and k+1 come from whole-vector loads and two-vector shuffles: an unaligned
  // reload of the slot the previous pixel has just stored (the horizontal path) would miss
  // store forwarding.
  const V down = K::down(), up = K::up();
  V before[NP], here[NP];
  T cap[NP];
  for (int i = 0; i < NP; ++i) {
    before[i] = K::load(prev[i] - kN);  // sentinels
    here[i] = K::load(prev[i]);
    cap[i] = K::clamp(int(mprev[i]) + p2e[i]);
  }
  for (int j = 0; j < nv; ++j) {
    const int o = j * kN;
    const V c = K::load_cost(cost + o), padv = K::load(pad + o);
    v16 s0 = {}, s1 = {};
    for (int i = 0; i < NP; ++i) {
      const V next = K::load(prev[i] + o + kN);
      const V a = here[i], b = __builtin_shuffle(before[i], a, down) + p1,
              e = __builtin_shuffle(a, next, up) + p1;
      before[i] = a;
      here[i] = next;
      const V t = vmin(vmin(a, b), vmin(e, V{} + cap[i]));
      const V l = padv ? sent : c + (t - mprev[i]);
      K::store(out[i] + o, l);
      mins[i] = vmin(mins[i], l);
      K::add_sum(s0, s1, l);
    }
    K::sums_in_order(s0, s1);
    store(sum + o, s0);
    if (kN > kLanes && o + kLanes < sum_lanes) store(sum + o + kLanes, s1);
  }
  for (int i = 0; i < NP; ++i) mout[i] = K::hmin(mins[i]);
}

/// Row buffers of one path: a slot of Ds lanes per column x = -1 .. W (the end slots stay
/// zero: L of an outside pixel is 0, which makes the first step L = C), lane 0 at offset
/// K::kN, sentinels around.
template <class T>
struct PathRows {
  int width = 0, ds = 0, off = 0;
  std::vector<T> buf[2];
  std::vector<T> mins[2];
  void init(int w, int dp, int d, int n, T sentinel) {
    width = w;
    off = n;
    ds = dp + 2 * n;
    for (int b = 0; b < 2; ++b) {
      buf[b].assign(std::size_t(w + 2) * ds, sentinel);
      for (int x = -1; x <= w; ++x) std::fill_n(lane0(b, x), d, T(0));
      mins[b].assign(std::size_t(w + 2), 0);
    }
  }
  T* lane0(int b, int x) { return buf[b].data() + std::size_t(x + 1) * ds + off; }
  T& min_of(int b, int x) { return mins[b][std::size_t(x + 1)]; }
};

/// The horizontal path of one row: two slots used in turn.
template <class T>
struct LineRow {
  std::vector<T> buf;
  int ds = 0, off = 0;
  void init(int dp, int n, T sentinel) {
    off = n;
    ds = dp + 2 * n;
    buf.assign(std::size_t(2) * ds, sentinel);
  }
  T* lane0(int b) { return buf.data() + std::size_t(b) * ds + off; }
};

template <class K, bool diagonals>
UAV_SGM_CLONES void aggregate(const cv::Mat& left, const std::uint8_t* costs, const SgmParams& p,
                              bool forward, RowMeeting& meeting) {
  using T = typename K::T;
  constexpr int kN = K::kN;
  const int w = left.cols, h = left.rows, dp = padded_lanes(p.num_disparities);
  const int dk = (p.num_disparities + kN - 1) / kN * kN;  // lanes of a K step
  const int nv = dk / kN, sx = forward ? 1 : -1;
  const T sentinel = K::sentinel(p.p1);
  std::vector<u16> row_sums(std::size_t(w) * dp);
  std::vector<T> pad(dk, 0);
  std::fill(pad.begin() + p.num_disparities, pad.end(), T(~T(0)));
  PathRows<T> vert, diag_a, diag_b;  // (0, sy), (sx, sy), (-sx, sy)
  const int d = p.num_disparities;
  vert.init(w, dk, d, kN, sentinel);
  if constexpr (diagonals) {
    diag_a.init(w, dk, d, kN, sentinel);
    diag_b.init(w, dk, d, kN, sentinel);
  }
  LineRow<T> line;
  line.init(dk, kN, sentinel);
  const T p1 = T(p.p1);
  const std::array<int, 256> p2_by_step = sgm_p2_table(p);
  int cur = 0;
  for (int yi = 0; yi < h; ++yi) {
    const int y = forward ? yi : h - 1 - yi;
    u16* const sums_row = meeting.start(y, row_sums.data());
    const int yp = std::clamp(y - (forward ? 1 : -1), 0, h - 1);  // the previous row
    const std::uint8_t* img = left.ptr<std::uint8_t>(y);
    const std::uint8_t* imgp = left.ptr<std::uint8_t>(yp);
    const std::uint8_t* cost = costs + std::size_t(y) * w * dp;
    const int prev = cur ^ 1;
    int lcur = 0;
    std::fill_n(line.lane0(1), d, T(0));  // L of the pixel before the row: 0, so L = C
    T line_min = 0;
    // The row's buffers, once per row (the compiler cannot keep the vectors' pointers in
    // registers across the stores of a step).
    const int ds = vert.ds;
    const T* const vert_prev = vert.lane0(prev, 0);
    T* const vert_cur = vert.lane0(cur, 0);
    const T* const vmin_prev = &vert.min_of(prev, 0);
    T* const vmin_cur = &vert.min_of(cur, 0);
    T* const line_slot[2] = {line.lane0(0), line.lane0(1)};
    const T* const padp = pad.data();
    auto p2_at = [&](int a, int b) { return p2_by_step[std::size_t(a > b ? a - b : b - a)]; };
    for (int xi = 0; xi < w; ++xi) {
      const int x = forward ? xi : w - 1 - xi;
      const int xb = std::clamp(x - sx, 0, w - 1);
      const std::uint8_t* c = cost + std::size_t(x) * dp;
      u16* s = sums_row + std::size_t(x) * dp;
      const int g = img[x];
      // The previous row of the first row, and the end slots, hold L = 0 (outside pixels).
      const T* pv_vert = vert_prev + std::ptrdiff_t(x) * ds;
      const T m_vert = vmin_prev[x];
      if constexpr (!diagonals) {
        const T* pv[2] = {line_slot[lcur ^ 1], pv_vert};
        const T mp[2] = {line_min, m_vert};
        const int p2e[2] = {p2_at(g, img[xb]), p2_at(g, imgp[x])};
        T* out[2] = {line_slot[lcur], vert_cur + std::ptrdiff_t(x) * ds};
        T mo[2];
        pixel_paths<K, 2>(pv, mp, c, p1, p2e, out, mo, s, nv, dp, padp, sentinel);
        line_min = mo[0];
        vmin_cur[x] = mo[1];
      } else {
        const int xf = std::clamp(x + sx, 0, w - 1);
        const int xa = x - sx, xc = x + sx;  // the diagonals' previous columns
        const T* pa = diag_a.lane0(prev, xa);
        const T* pb = diag_b.lane0(prev, xc);
        const T ma = diag_a.min_of(prev, xa), mb = diag_b.min_of(prev, xc);
        const T* pv[4] = {line_slot[lcur ^ 1], pv_vert, pa, pb};
        const T mp[4] = {line_min, m_vert, ma, mb};
        const int p2e[4] = {p2_at(g, img[xb]), p2_at(g, imgp[x]), p2_at(g, imgp[xb]),
                            p2_at(g, imgp[xf])};
        T* out[4] = {line_slot[lcur], vert_cur + std::ptrdiff_t(x) * ds, diag_a.lane0(cur, x),
                     diag_b.lane0(cur, x)};
        T mo[4];
        pixel_paths<K, 4>(pv, mp, c, p1, p2e, out, mo, s, nv, dp, padp, sentinel);
        line_min = mo[0];
        vmin_cur[x] = mo[1];
        diag_a.min_of(cur, x) = mo[2];
        diag_b.min_of(cur, x) = mo[3];
      }
      lcur ^= 1;
    }
    meeting.finish(y, sums_row);
    cur ^= 1;
  }
}

/// The steps of aggregate4_bytes that x86 does in fewer instructions than the generic vectors
/// give: the smallest of 32 byte lanes, in every lane (all) or as a value (first), and the two
/// paths' L widened and added into 16-bit sums in lane order (sum_pair: s0 lanes 0..15, s1
/// 16..31). Here: XOR butterflies and unpacks.
struct BytesGeneric {
  static v8x32 all(v8x32 v) { return Lanes8::hmin_all(v); }
  static std::uint8_t first(v8x32 v) { return Lanes8::hmin(v); }
  static void sum_pair(v8x32 l0, v8x32 l1, v16& s0, v16& s1) {
    s0 = v16{};
    s1 = v16{};
    Lanes8::add_sum(s0, s1, l0);
    Lanes8::add_sum(s0, s1, l1);
    Lanes8::sums_in_order(s0, s1);
  }
};

#if defined(UAV_SGM_VERSIONS)
/// The same by SSE4.1 / AVX2 instructions (only the AVX2 and AVX-512 versions below use it).
/// Minima: PHMINPOSUW on the two halves' minimum with its byte pairs' minima as words (the
/// high byte min(odd byte, 0) = 0): 5 steps instead of 10 on a pixel's chain. Sums: the two
/// paths' bytes interleaved and each pair added by PMADDUBSW with ones (l0 + l1 <= 510, no
/// saturation): 2 unpacks and 2 multiply-adds instead of 4 widenings and 2 additions.
struct BytesX86 {
  __attribute__((target("avx2"))) static __m128i smallest(v8x32 v) {
    __m256i a;
    std::memcpy(&a, &v, sizeof a);
    const __m128i m = _mm_min_epu8(_mm256_castsi256_si128(a), _mm256_extracti128_si256(a, 1));
    return _mm_minpos_epu16(_mm_min_epu8(m, _mm_srli_epi16(m, 8)));
  }
  __attribute__((target("avx2"))) static v8x32 all(v8x32 v) {
    const __m256i b = _mm256_broadcastb_epi8(smallest(v));
    v8x32 r;
    std::memcpy(&r, &b, sizeof r);
    return r;
  }
  __attribute__((target("avx2"))) static std::uint8_t first(v8x32 v) {
    return std::uint8_t(_mm_cvtsi128_si32(smallest(v)));
  }
  __attribute__((target("avx2"))) static void sum_pair(v8x32 l0, v8x32 l1, v16& s0, v16& s1) {
    __m256i a, b;
    std::memcpy(&a, &l0, sizeof a);
    std::memcpy(&b, &l1, sizeof b);
    const __m256i ones = _mm256_set1_epi8(1);
    // Lanes 0..7 and 16..23 (lo), 8..15 and 24..31 (hi), then in order.
    const __m256i lo = _mm256_maddubs_epi16(_mm256_unpacklo_epi8(a, b), ones);
    const __m256i hi = _mm256_maddubs_epi16(_mm256_unpackhi_epi8(a, b), ones);
    const __m256i first = _mm256_permute2x128_si256(lo, hi, 0x20);
    const __m256i second = _mm256_permute2x128_si256(lo, hi, 0x31);
    std::memcpy(&s0, &first, sizeof s0);
    std::memcpy(&s1, &second, sizeof s1);
  }
};
#endif

/// The 4-path half on 8-bit lanes with NV vectors of 32 lanes (D <= 32 NV; Pad: D < 32 NV):
/// the same L as aggregate<Lanes8, false>, with the horizontal path's L kept in registers from
/// one pixel to the next (no slot to store and reload) and the vertical path's slot pointers
/// stepped along the row.
template <int NV, bool Pad, class Steps>
__attribute__((always_inline)) inline void aggregate4_bytes(const cv::Mat& left,
                                                            const std::uint8_t* costs,
                                                            const SgmParams& p, bool forward,
                                                            RowMeeting& meeting) {
  using K = Lanes8;
  using T = K::T;
  using V = K::V;
  constexpr int kN = K::kN;
  const int w = left.cols, h = left.rows, dp = padded_lanes(p.num_disparities);
  const int d = p.num_disparities, sx = forward ? 1 : -1;
  const T sentinel = K::sentinel(p.p1);
  const V sent = V{} + sentinel, down = K::down(), up = K::up();
  auto vmin = [](V a, V b) { return a < b ? a : b; };
  std::vector<u16> row_sums(std::size_t(w) * dp);
  V pad[NV], line0[NV];  // the lanes past D; L = 0 before the row (sentinels past D)
  for (int j = 0; j < NV; ++j)
    for (int k = 0; k < kN; ++k) {
      const bool past = j * kN + k >= d;
      pad[j][k] = past ? T(~T(0)) : T(0);
      line0[j][k] = past ? sentinel : T(0);
    }
  PathRows<T> vert;
  vert.init(w, NV * kN, d, kN, sentinel);
  const V p1 = V{} + T(p.p1);
  const std::array<int, 256> p2_by_step = sgm_p2_table(p);
  auto p2_at = [&](int a, int b) { return p2_by_step[std::size_t(a > b ? a - b : b - a)]; };
  const std::ptrdiff_t ds = vert.ds, step = sx * ds, cstep = std::ptrdiff_t(sx) * dp;
  int cur = 0;
  for (int yi = 0; yi < h; ++yi) {
    const int y = forward ? yi : h - 1 - yi;
    u16* const sums_row = meeting.start(y, row_sums.data());
    const int yp = std::clamp(y - (forward ? 1 : -1), 0, h - 1);
    const std::uint8_t* img = left.ptr<std::uint8_t>(y);
    const std::uint8_t* imgp = left.ptr<std::uint8_t>(yp);
    const int prev = cur ^ 1, x0 = forward ? 0 : w - 1;
    const T* pv = vert.lane0(prev, x0);
    T* out = vert.lane0(cur, x0);
    const T* mprev = &vert.min_of(prev, x0);
    T* mcur = &vert.min_of(cur, x0);
    const std::uint8_t* c = costs + (std::size_t(y) * w + x0) * dp;
    u16* s = sums_row + std::size_t(x0) * dp;
    V line[NV];
    for (int j = 0; j < NV; ++j) line[j] = line0[j];
    // The horizontal path's smallest L in every lane: kept as a vector from one pixel to the
    // next (no extract and broadcast on the path's chain).
    V line_min = V{};
    for (int xi = 0; xi < w;
         ++xi, pv += step, out += step, mprev += sx, mcur += sx, c += cstep, s += cstep) {
      const int x = x0 + sx * xi, xb = std::clamp(x - sx, 0, w - 1), g = img[x];
      const T m_vert = *mprev;
      // min(m + P2', 255) as min(m, 255 - P2') + P2' (P2' <= P2 < 255).
      const int p2l = p2_at(g, img[xb]);
      const V cap_l = vmin(line_min, V{} + T(255 - p2l)) + T(p2l);
      const V cap_v = V{} + K::clamp(int(m_vert) + p2_at(g, imgp[x]));
      const V ml = line_min, mv = V{} + m_vert;
      V min_l = sent, min_v = sent, before_v = K::load(pv - kN), here_v = K::load(pv);
      V next_line[NV];
      for (int j = 0; j < NV; ++j) {
        const int o = j * kN;
        const V cost = K::load_cost(c + o);
        // The horizontal path from the registers (sentinels at both ends).
        const V a = line[j], before = j > 0 ? line[j - 1] : sent,
                after = j + 1 < NV ? line[j + 1] : sent;
        const V tl = vmin(vmin(a, __builtin_shuffle(before, a, down) + p1),
                          vmin(__builtin_shuffle(a, after, up) + p1, cap_l));
        const V l0 = Pad ? (pad[j] ? sent : cost + (tl - ml)) : cost + (tl - ml);
        next_line[j] = l0;
        min_l = vmin(min_l, l0);
        // The vertical path from the previous row's slot.
        const V next_v = K::load(pv + o + kN);
        const V tv = vmin(vmin(here_v, __builtin_shuffle(before_v, here_v, down) + p1),
                          vmin(__builtin_shuffle(here_v, next_v, up) + p1, cap_v));
        before_v = here_v;
        here_v = next_v;
        const V l1 = Pad ? (pad[j] ? sent : cost + (tv - mv)) : cost + (tv - mv);
        K::store(out + o, l1);
        min_v = vmin(min_v, l1);
        v16 s0, s1;
        Steps::sum_pair(l0, l1, s0, s1);
        store(s + o, s0);
        if (!Pad || o + kLanes < dp) store(s + o + kLanes, s1);
      }
      for (int j = 0; j < NV; ++j) line[j] = next_line[j];
      line_min = Steps::all(min_l);
      *mcur = Steps::first(min_v);
    }
    meeting.finish(y, sums_row);
    cur ^= 1;
  }
}

using Half = void (*)(const cv::Mat&, const std::uint8_t*, const SgmParams&, bool, RowMeeting&);

/// aggregate4_bytes compiled for one instruction set: the baseline, x86-64-v3 (AVX2) or
/// x86-64-v4 (AVX-512); picked once by the CPU (integer only: every version gives the same L).
struct BytesBaseline {
  template <int NV, bool Pad>
  static void run(const cv::Mat& left, const std::uint8_t* costs, const SgmParams& p, bool forward,
                  RowMeeting& meeting) {
    aggregate4_bytes<NV, Pad, BytesGeneric>(left, costs, p, forward, meeting);
  }
};
#if defined(UAV_SGM_VERSIONS)
struct BytesV3 {
  template <int NV, bool Pad>
  __attribute__((target("arch=x86-64-v3"))) static void run(const cv::Mat& left,
                                                            const std::uint8_t* costs,
                                                            const SgmParams& p, bool forward,
                                                            RowMeeting& meeting) {
    aggregate4_bytes<NV, Pad, BytesX86>(left, costs, p, forward, meeting);
  }
};
struct BytesV4 {
  template <int NV, bool Pad>
  __attribute__((target("arch=x86-64-v4"))) static void run(const cv::Mat& left,
                                                            const std::uint8_t* costs,
                                                            const SgmParams& p, bool forward,
                                                            RowMeeting& meeting) {
    aggregate4_bytes<NV, Pad, BytesX86>(left, costs, p, forward, meeting);
  }
};
#endif

/// The version for 1 to 4 vectors of 32 lanes (nv = vectors - 1), with pad lanes or none.
template <class Isa>
Half bytes_half(int nv, bool pad) {
  static constexpr Half kHalves[2][4] = {{Isa::template run<1, false>, Isa::template run<2, false>,
                                          Isa::template run<3, false>, Isa::template run<4, false>},
                                         {Isa::template run<1, true>, Isa::template run<2, true>,
                                          Isa::template run<3, true>, Isa::template run<4, true>}};
  return kHalves[pad][nv];
}

Half bytes_half_for_cpu(int nv, bool pad) {
#if defined(UAV_SGM_VERSIONS)
  if (isa_level() == 4) return bytes_half<BytesV4>(nv, pad);
  if (isa_level() == 3) return bytes_half<BytesV3>(nv, pad);
#endif
  return bytes_half<BytesBaseline>(nv, pad);
}

}  // namespace

void aggregate_half(const cv::Mat& left, const std::uint8_t* costs, const SgmParams& p,
                    bool forward, RowMeeting& meeting) {
  const bool bytes = p.p1 + p.p2 + kSgmInvalidCost <= 255;  // every L fits a byte
  if (p.paths == 8)
    (bytes ? aggregate<Lanes8, true> : aggregate<Lanes16, true>)(left, costs, p, forward, meeting);
  else if (bytes && p.num_disparities <= 4 * Lanes8::kN) {
    // The horizontal path in registers: 1 to 4 vectors of 32 lanes, pad lanes or none.
    const int nv = (p.num_disparities - 1) / Lanes8::kN;
    bytes_half_for_cpu(nv, p.num_disparities % Lanes8::kN != 0)(left, costs, p, forward, meeting);
  } else
    (bytes ? aggregate<Lanes8, false> : aggregate<Lanes16, false>)(left, costs, p, forward,
                                                                   meeting);
}

}  // namespace uav::fallback::sgm
