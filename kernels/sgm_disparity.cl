// sgm_disparity.cl - semi-global matching (census cost) in the stages of the CPU twin
// (fallback/sgm_disparity.cpp): census, aggregate (one launch per path direction, each adding
// its L_r to the sum volume; cost computed on the fly), select, right (the right view's best
// lane), lr, median. Lane k holds disparity m + k; the sum volume holds DP lanes per pixel.
// Build options: -DVEC=<4|8|16> (lanes per vector), -DDP=<D rounded up to a multiple of VEC>,
// -DCW, -DCH (census window), -DDISP (D), -DMINDISP (m).
#if !defined(VEC) || !defined(DP) || !defined(CW) || !defined(CH) || !defined(DISP) || \
    !defined(MINDISP)
#error "sgm_disparity.cl needs -DVEC -DDP -DCW -DCH -DDISP -DMINDISP"
#endif

#define CAT_(a, b) a##b
#define CAT(a, b) CAT_(a, b)
#define USHORTV CAT(ushort, VEC)
#define VLOAD CAT(vload, VEC)
#define VSTORE CAT(vstore, VEC)
#define NV (DP / VEC)
// Lanes left out of a step: above every real L and S, and +P1 does not wrap (as the twin).
#define BIG 0x7fff
#define DS (DP + 2 * VEC)

/// Census code of pixel (x, y) (window CW x CH, replicate border, first offset highest).
inline ulong census_at(__global const uchar* img, int w, int h, int t, int x, int y) {
  const int rw = (CW - 1) / 2, rh = (CH - 1) / 2;
  const int c = img[y * w + x];
  ulong code = 0;
  for (int j = -rh; j <= rh; ++j) {
    const int yy = border_replicate(y + j, h);
    for (int i = -rw; i <= rw; ++i) {
      if (j == 0 && i == 0) continue;
      code = (code << 1) | (ulong)((int)img[yy * w + border_replicate(x + i, w)] + t < c);
    }
  }
  return code;
}

__kernel void sgm_disparity_census(__global const uchar* img, int w, int h, int t,
                                   __global ulong* codes) {
  const int x = get_global_id(0), y = get_global_id(1);
  if (x >= w || y >= h) return;
  codes[y * w + x] = census_at(img, w, h, t, x, y);
}

/// CPU devices: 16 pixels of a row per work-item, with explicit vectors over x (PoCL turns the
/// per-pixel kernel's clamped loads into gathers); the same codes. The bits are gathered in
/// byte planes first (8 offsets a plane: q + t < c <=> q < c -sat t, a bit = min(c' -sat q, 1)),
/// then shifted into the 64-bit codes, as the twin does. Pixels whose window leaves the row's
/// ends take the per-pixel path.
__kernel void sgm_disparity_census16(__global const uchar* img, int w, int h, int t,
                                     __global ulong* codes) {
  const int x0 = get_global_id(0) * 16, y = get_global_id(1);
  if (x0 >= w || y >= h) return;
  const int rw = (CW - 1) / 2, rh = (CH - 1) / 2, nbits = CW * CH - 1;
  if (x0 < rw || x0 + 16 + rw > w) {
    for (int x = x0; x < min(x0 + 16, w); ++x) codes[y * w + x] = census_at(img, w, h, t, x, y);
    return;
  }
  const uchar16 lowered = sub_sat(vload16(0, img + y * w + x0), (uchar16)((uchar)t));
  ulong16 code = (ulong16)(0);
  uchar16 plane = (uchar16)(0);
  int in_plane = 0, done = 0;
  for (int j = -rh; j <= rh; ++j) {
    __global const uchar* row = img + border_replicate(y + j, h) * w + x0;
    for (int i = -rw; i <= rw; ++i) {
      if (j == 0 && i == 0) continue;
      const uchar16 q = vload16(0, row + i);
      plane = (plane + plane) | min(sub_sat(lowered, q), (uchar16)(1));
      if (++in_plane == 8) {
        done += 8;
        code |= convert_ulong16(plane) << (ulong)(nbits - done);
        plane = (uchar16)(0);
        in_plane = 0;
      }
    }
  }
  if (in_plane) code |= convert_ulong16(plane) << (ulong)(nbits - done - in_plane);
  vstore16(code, 0, codes + y * w + x0);
}

/// P2' of a step between grey levels a and b; `floor` = max(P1, f).
inline int p2_effective(int floor, int p2, int g, int a, int b) {
  if (g <= 0) return p2;
  return max(floor, p2 * g / (g + (int)abs(a - b)));
}

/// The first pixel of line `i` of direction (dx, dy): lines start where p - r is outside.
inline int2 line_start(int i, int dx, int dy, int w, int h) {
  const int x0 = dx > 0 ? 0 : w - 1, y0 = dy > 0 ? 0 : h - 1;
  if (dx == 0) return (int2)(i, y0);
  if (dy == 0 || i < h) return (int2)(x0, dy > 0 ? i : h - 1 - i);
  const int j = i - h;  // the rest start on the first row, beside the corner column
  return (int2)(dx > 0 ? 1 + j : w - 2 - j, y0);
}

/// One work-item walks one line of direction (dx, dy): L_r of every pixel, added to (or,
/// with first = 1, stored into) the sum volume.
__kernel void sgm_disparity_aggregate(__global const ulong* cl, __global const ulong* cr,
                                      __global const uchar* img, int w, int h, int dx, int dy,
                                      int nlines, int p1, int p2, int p2_edge, int p2_floor,
                                      int first, __global ushort* sums) {
  const int line = get_global_id(0);
  if (line >= nlines) return;
  ushort lp[2][DS];
  ushort cost[DP];
  for (int b = 0; b < 2; ++b)
    for (int k = 0; k < DS; ++k) lp[b][k] = (k >= VEC && k < VEC + DISP) ? 0 : BIG;
  int2 p = line_start(line, dx, dy, w, h);
  int cur = 0;
  ushort mprev = 0;
  int gprev = img[p.y * w + p.x];
  while (p.x >= 0 && p.x < w && p.y >= 0 && p.y < h) {
    const int x = p.x, pix = p.y * w + x;
    const ulong c = cl[pix];
    for (int k = 0; k < DP; ++k) {
      const int xr = clamp(x - MINDISP - k, 0, w - 1);
      const ushort pc = (ushort)popcount(c ^ cr[p.y * w + xr]);
      cost[k] = k >= DISP ? 0 : pc;  // out of view: the border column's distance
    }
    const int g = img[pix];
    const ushort p2e = (ushort)p2_effective(max(p1, p2_floor), p2, p2_edge, g, gprev);
    const int prev = cur ^ 1;
    USHORTV mins = (USHORTV)(BIG);
    const USHORTV mv = (USHORTV)(mprev), bound = (USHORTV)((ushort)(mprev + p2e));
    const USHORTV p1v = (USHORTV)((ushort)p1);
    __global ushort* s = sums + (size_t)pix * DP;
    for (int j = 0; j < NV; ++j) {
      const int o = VEC + j * VEC;
      const USHORTV a = VLOAD(0, &lp[prev][o]);
      const USHORTV b = VLOAD(0, &lp[prev][o - 1]) + p1v;
      const USHORTV e = VLOAD(0, &lp[prev][o + 1]) + p1v;
      const USHORTV t = min(min(a, b), min(e, bound));
      USHORTV l = VLOAD(0, &cost[j * VEC]) + t - mv;
      if (j == NV - 1) {
        for (int i = 0; i < VEC; ++i)
          if (j * VEC + i >= DISP) ((ushort*)&l)[i] = BIG;
      }
      VSTORE(l, 0, &lp[cur][o]);
      mins = min(mins, l);
      VSTORE(first ? l : VLOAD(0, s + j * VEC) + l, 0, s + j * VEC);
    }
    ushort mn = BIG;
    for (int i = 0; i < VEC; ++i) mn = min(mn, ((ushort*)&mins)[i]);
    mprev = mn;
    gprev = g;
    cur = prev;
    p += (int2)(dx, dy);
  }
}

/// The twin's border rule: lane k is one of the CW / 4 valid lanes next to lanes the right
/// image cannot show (they take its border column's distance); a winner there is invalid.
inline bool beside_out_of_view(int k, int lo, int hi) {
  return (hi < DISP - 1 && k > hi - CW / 4) || (lo > 0 && k < lo + CW / 4);
}

/// Winner-take-all, uniqueness and sub-pixel of each pixel: raw x16 output and k* (-1 when
/// invalid).
__kernel void sgm_disparity_select(__global const ushort* sums, int w, int h, int uniqueness,
                                   int subpixel, __global short* raw, __global int* best) {
  const int x = get_global_id(0), y = get_global_id(1);
  if (x >= w || y >= h) return;
  const int pix = y * w + x;
  const short invalid = (short)((MINDISP - 1) * 16);
  const int lo = max(0, x - MINDISP - w + 1), hi = min(DISP - 1, x - MINDISP);
  raw[pix] = invalid;
  best[pix] = -1;
  if (lo > hi) return;
  __global const ushort* s = sums + (size_t)pix * DP;
  uint key = 0xffffffffu;
  for (int k = lo; k <= hi; ++k) key = min(key, ((uint)s[k] << 8) | (uint)k);
  const int kb = (int)(key & 255u), sb = (int)(key >> 8);
  if (beside_out_of_view(kb, lo, hi)) return;
  if (uniqueness > 0) {
    uint s2 = 0xffffffffu;
    for (int k = lo; k <= hi; ++k)
      if ((int)abs(k - kb) >= 2) s2 = min(s2, (uint)s[k]);
    if (s2 != 0xffffffffu && 100 * (long)s2 <= (100 + (long)uniqueness) * sb) return;
  }
  int d16 = (MINDISP + kb) * 16;
  if (subpixel && kb != lo && kb != hi) {
    const int cm = s[kb - 1], cp = s[kb + 1];
    const int n = 16 * (cm - cp), q = 2 * (cm + cp - 2 * sb);
    if (q > 0) {
      const int a = (2 * (int)abs(n) + q) / (2 * q);
      d16 += n < 0 ? -a : a;
    }
  }
  raw[pix] = (short)d16;
  best[pix] = kb;
}

/// The right view's best lane of right pixel (xr, y): argmin_k S(xr + m + k, y, k), ties to
/// the smallest k (-1 when no lane reaches it).
__kernel void sgm_disparity_right(__global const ushort* sums, int w, int h,
                                  __global int* right_lane) {
  const int xr = get_global_id(0), y = get_global_id(1);
  if (xr >= w || y >= h) return;
  uint best = 0xffffffffu;
  for (int k = 0; k < DISP; ++k) {
    const int x = xr + MINDISP + k;
    if (x < 0 || x >= w) continue;
    best = min(best, ((uint)sums[(size_t)(y * w + x) * DP + k] << 8) | (uint)k);
  }
  right_lane[y * w + xr] = best == 0xffffffffu ? -1 : (int)(best & 255u);
}

/// Left-right check: invalidates pixels whose right match prefers another lane.
__kernel void sgm_disparity_lr(__global const int* best, __global const int* right_lane, int w,
                               int h, int lr_max_diff, __global short* raw) {
  const int x = get_global_id(0), y = get_global_id(1);
  if (x >= w || y >= h) return;
  const int pix = y * w + x, kb = best[pix];
  if (kb < 0) return;
  const int xr = x - MINDISP - kb;
  if ((int)abs(kb - right_lane[y * w + xr]) > lr_max_diff) raw[pix] = (short)((MINDISP - 1) * 16);
}

inline void sort2(short* a, short* b) {
  const short lo = min(*a, *b), hi = max(*a, *b);
  *a = lo;
  *b = hi;
}

/// The exchange network of a 3x3 median: v[4] ends as the median of v[0..8].
#define MEDIAN9_NETWORK(S) \
  S(1, 2)                  \
  S(4, 5)                  \
  S(7, 8)                  \
  S(0, 1)                  \
  S(3, 4)                  \
  S(6, 7)                  \
  S(1, 2)                  \
  S(4, 5) S(7, 8) S(0, 3) S(5, 8) S(4, 7) S(3, 6) S(1, 4) S(2, 5) S(4, 7) S(4, 2) S(6, 4) S(4, 2)
#define SORT2_AT(a, b) sort2(&v[a], &v[b]);

/// The 3x3 median at (x, y) (the twin's exchange network); border pixels are copied.
inline short median_at(__global const short* src, int w, int h, int x, int y) {
  if (x == 0 || y == 0 || x == w - 1 || y == h - 1) return src[y * w + x];
  short v[9];
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) v[j * 3 + i] = src[(y + j - 1) * w + x + i - 1];
  MEDIAN9_NETWORK(SORT2_AT)
  return v[4];
}

/// 3x3 median, one pixel per work-item.
__kernel void sgm_disparity_median(__global const short* src, int w, int h, __global short* dst) {
  const int x = get_global_id(0), y = get_global_id(1);
  if (x >= w || y >= h) return;
  dst[y * w + x] = median_at(src, w, h, x, y);
}

#if VEC == 16
// ---- CPU-device layout (the twin's structure): two work-items, one per half of the paths
// (0: from the left and the top, rows top-down; 1: from the right and the bottom), each
// writing its own sum volume; then one work-item per row for select, right view and check.

// Unaligned 16-lane accesses through an under-aligned vector type: PoCL splits vload16 /
// vstore16 into single elements (as sad_disparity.cl notes).
typedef ushort16 __attribute__((aligned(2))) ushort16_u;
typedef ulong16 __attribute__((aligned(8))) ulong16_u;
#define LD16(p) (*(__global const ushort16_u*)(p))
#define ST16(v, p) (*(__global ushort16_u*)(p) = (v))
typedef uchar16 __attribute__((aligned(1))) uchar16_u;
#define LD16B(p) (*(__global const uchar16_u*)(p))

/// Lanes k-1 (down) and k+1 (up) of a vector from its neighbours (constant swizzles; PoCL
/// calls a library function for shuffle2).
#define SHIFT_DOWN(a, b) (ushort16)((a).sF, (b).s0, (b).s123, (b).s4567, (b).s89AB, (b).sCDE)
#define SHIFT_UP(a, b) (ushort16)((a).s123, (a).s4567, (a).s89AB, (a).sCDE, (a).sF, (b).s0)
#define LANE_IDX16 (ushort16)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)

inline ushort hmin16(ushort16 v) {
  ushort8 a = min(v.lo, v.hi);
  ushort4 b = min(a.lo, a.hi);
  ushort2 c = min(b.lo, b.hi);
  return min(c.x, c.y);
}

/// One path step of one pixel: out = L(p, .) from prev = L(p - r, .) (slot lane 0, sentinels
/// around) with minimum mprev; adds to *acc (NV vectors); returns min out.
inline ushort path_step(__global const ushort* prev, ushort mprev, __global const uchar* cost,
                        ushort p1, ushort p2e, __global ushort* out, __global ushort* acc,
                        int first_path) {
  ushort16 mins = (ushort16)(BIG);
  ushort16 before = LD16(prev - 16), here = LD16(prev);
  const ushort16 bound = (ushort16)((ushort)(mprev + p2e)), mv = (ushort16)(mprev);
  for (int j = 0; j < NV; ++j) {
    const ushort16 next = LD16(prev + j * 16 + 16);
    const ushort16 b = SHIFT_DOWN(before, here) + (ushort16)(p1);
    const ushort16 e = SHIFT_UP(here, next) + (ushort16)(p1);
    const ushort16 t = min(min(here, b), min(e, bound));
    // Pad lanes (k >= D) hold cost 0, so l <= P2 < 0x8000 there and l | BIG = BIG.
    const ushort16 idx = LANE_IDX16 + (ushort16)((ushort)(j * 16));
    const ushort16 l = (convert_ushort16(LD16B(cost + j * 16)) + t - mv) |
                       (as_ushort16(idx >= (ushort16)((ushort)DISP)) & (ushort16)(BIG));
    ST16(l, out + j * 16);
    mins = min(mins, l);
    ST16(first_path ? l : LD16((acc) + j * 16) + l, acc + j * 16);
    before = here;
    here = next;
  }
  return hmin16(mins);
}

/// Two path steps of one pixel at once (the 4-path case: the line and the vertical of a
/// half), vector by vector: their sum goes to acc in one store. Returns the minima in *m0, *m1.
inline void path_steps2(__global const ushort* prev0, ushort mprev0, ushort p2e0,
                        __global ushort* out0, __global const ushort* prev1, ushort mprev1,
                        ushort p2e1, __global ushort* out1, __global const uchar* cost, ushort p1,
                        __global ushort* acc, ushort* m0, ushort* m1) {
  ushort16 mins0 = (ushort16)(BIG), mins1 = (ushort16)(BIG);
  ushort16 before0 = LD16(prev0 - 16), here0 = LD16(prev0);
  ushort16 before1 = LD16(prev1 - 16), here1 = LD16(prev1);
  const ushort16 bound0 = (ushort16)((ushort)(mprev0 + p2e0)), mv0 = (ushort16)(mprev0);
  const ushort16 bound1 = (ushort16)((ushort)(mprev1 + p2e1)), mv1 = (ushort16)(mprev1);
  for (int j = 0; j < NV; ++j) {
    const ushort16 idx = LANE_IDX16 + (ushort16)((ushort)(j * 16));
    const ushort16 c = convert_ushort16(LD16B(cost + j * 16));
    const ushort16 pad = as_ushort16(idx >= (ushort16)((ushort)DISP)) & (ushort16)(BIG);
    const ushort16 next0 = LD16(prev0 + j * 16 + 16), next1 = LD16(prev1 + j * 16 + 16);
    const ushort16 t0 = min(min(here0, SHIFT_DOWN(before0, here0) + (ushort16)(p1)),
                            min(SHIFT_UP(here0, next0) + (ushort16)(p1), bound0));
    const ushort16 t1 = min(min(here1, SHIFT_DOWN(before1, here1) + (ushort16)(p1)),
                            min(SHIFT_UP(here1, next1) + (ushort16)(p1), bound1));
    const ushort16 l0 = (c + t0 - mv0) | pad, l1 = (c + t1 - mv1) | pad;
    ST16(l0, out0 + j * 16);
    ST16(l1, out1 + j * 16);
    ST16(l0 + l1, acc + j * 16);
    mins0 = min(mins0, l0);
    mins1 = min(mins1, l1);
    before0 = here0;
    here0 = next0;
    before1 = here1;
    here1 = next1;
  }
  *m0 = hmin16(mins0);
  *m1 = hmin16(mins1);
}

/// Slot of column x (-1..W) in a row buffer of (W + 2) slots of DS lanes, lane 0 at +16.
#define SLOT(buf, b, x) ((buf) + ((size_t)(b) * (w + 2) + (size_t)((x) + 1)) * DS + 16)

#if defined(__AVX2__)
// PoCL lowers popcount(ulong16) to 128-bit steps; with AVX2 the nibble lookups (PSHUFB) and
// byte sums (PSADBW) run on 256 bits, as in the twin (x86 builtins in GCC-style vectors).
typedef char v32c __attribute__((vector_size(32)));
typedef int v8i __attribute__((vector_size(32)));
typedef long v4l __attribute__((vector_size(32)));
typedef ulong v4ul __attribute__((vector_size(32)));
typedef char v16c __attribute__((vector_size(16)));
typedef v4l __attribute__((aligned(8))) v4l_u;
typedef v16c __attribute__((aligned(1))) v16c_u;

/// popcount(c ^ r[i]), i = 0..3, each in the low byte of its 64-bit lane.
inline v4l distances4_avx2(v4l c, __global const ulong* r) {
  const v32c lut = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4,
                    0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
  const v32c zero = lut - lut, nibble = zero + (char)15;
  const v4l v = c ^ *(__global const v4l_u*)r;
  const v32c lo = __builtin_ia32_pshufb256(lut, (v32c)v & nibble);
  const v32c hi = __builtin_ia32_pshufb256(lut, (v32c)((v4ul)v >> 4) & nibble);
  return (v4l)__builtin_ia32_psadbw256(lo + hi, zero);
}

/// popcount(c ^ r[k]), k = 0..15, as 16 bytes in lane order: four groups of four 64-bit lanes
/// shifted into one register (byte i of lane j: k = 4 i + j), their low words gathered, then
/// the 4 x 4 bytes transposed.
inline v16c distances16_avx2(ulong code, __global const ulong* r) {
  const v4l c = (v4l)((v32c){0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                             0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}) +
                (long)code;
  const v4l t = distances4_avx2(c, r) | (distances4_avx2(c, r + 4) << 8) |
                (distances4_avx2(c, r + 8) << 16) | (distances4_avx2(c, r + 12) << 24);
  const v8i g = __builtin_ia32_permvarsi256((v8i)t, (v8i){0, 2, 4, 6, 1, 3, 5, 7});
  const v16c low = __builtin_shufflevector((v32c)g, (v32c)g, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11,
                                           12, 13, 14, 15);
  return __builtin_ia32_pshufb128(low,
                                  (v16c){0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15});
}
#endif

/// The arguments of the row-layout aggregation kernels (scratch of 16- or 8-bit lanes): the
/// costs, the left image, the parameters, the halves' sum volumes, the scratch, the steps of
/// this launch, and select's arguments for the rows a half selects.
#define AGGREGATE_ROWS_ARGS(SCRATCH_T)                                                             \
  __global const uchar *costs, __global const uchar *img, int w, int h, int paths, int p1, int p2, \
      int p2_edge, int p2_floor, __global ushort *sums_fw, __global ushort *sums_bw,               \
      __global SCRATCH_T *scratch, int step0, int step1, int select, int uniqueness, int subpixel, \
      int lr_max_diff, __global short *sel_scratch, __global short *raw
/// Work-item 0 is the forward half, 1 the backward one.
#define AGGREGATE_ROWS_HALF                                                         \
  const int part = get_global_id(0);                                                \
  if (part > 1) return;                                                             \
  const int forward = part == 0, sx = forward ? 1 : -1, npath = paths == 8 ? 4 : 2; \
  __global ushort* sums = forward ? sums_fw : sums_bw;                              \
  int p2t[256]; /* P2' by grey-level step: one division per level */                \
  for (int i = 0; i < 256; ++i) p2t[i] = p2_effective(max(p1, p2_floor), p2, p2_edge, i, 0);

/// Step yi of a half: its row y, the previous row yp, the row's costs, and which row buffers
/// hold the current and the previous row.
#define AGGREGATE_ROWS_ROW                                \
  const int cur = yi & 1, prev = cur ^ 1;                 \
  const int y = forward ? yi : h - 1 - yi;                \
  const int yp = clamp(y - (forward ? 1 : -1), 0, h - 1); \
  __global const uchar* cost = costs + (size_t)y * w * DP;

/// The state of a half at its first step: line slots all sentinels, row buffers L = 0 in the
/// lanes below D and sentinels around, minima 0. A later launch carries the state over.
#define INIT_HALF_STATE(T, SLOTM, PAD, LANES, SLOT_LANES, SENT, NBUF)                              \
  if (step0 == 0) {                                                                                \
    for (size_t i = 0; i < 2 * (SLOT_LANES); ++i) line[i] = (SENT);                                \
    for (int v = 0; v < (NBUF); ++v)                                                               \
      for (int b = 0; b < 2; ++b)                                                                  \
        for (int x = -1; x <= w; ++x) {                                                            \
          __global T* s = SLOTM(rows + v * row_buf, b, x);                                         \
          for (int k = -(PAD); k < (LANES) + (PAD); ++k) s[k] = (k >= 0 && k < DISP) ? 0 : (SENT); \
          mins[(v * 2 + b) * (w + 2) + x + 1] = 0;                                                 \
        }                                                                                          \
  }

/// CPU devices: the census distances of row y = get_global_id(0) as bytes (W x DP: lanes the
/// right image cannot show take its border column's, pad lanes 0), computed once and read by
/// both halves.
/// `revs` holds a reversed right row per row.
__kernel void sgm_disparity_cost_rows(__global const ulong* cl, __global const ulong* cr, int w,
                                      int h, __global ulong* revs, __global uchar* costs) {
  const int y = get_global_id(0);
  if (y >= h) return;
  __global ulong* rev = revs + (size_t)y * (w + DP);
  __global uchar* cost = costs + (size_t)y * w * DP;
  // The right row reversed, rev[j] = codeR(clamp(W - 1 - m - j, 0, W - 1)): lane k of pixel
  // x reads rev[W - 1 - x + k], ascending, eight lanes a vector.
  for (int j = 0; j < w + DP; ++j) rev[j] = cr[y * w + clamp(w - 1 - MINDISP - j, 0, w - 1)];
  for (int x = 0; x < w; ++x) {
    const ulong16 c = (ulong16)(cl[y * w + x]);
    __global uchar* o = cost + (size_t)x * DP;
    __global const ulong* r = rev + (w - 1 - x);
    for (int j = 0; j < DP / 16; ++j) {
      const int k0 = j * 16;
      if (k0 + 15 < DISP) {  // no pad lane
#if defined(__AVX2__)
        *(__global v16c_u*)(o + k0) = distances16_avx2(cl[y * w + x], r + k0);
#else
        *(__global uchar16_u*)(o + k0) =
            convert_uchar16(popcount(c ^ *(__global const ulong16_u*)(r + k0)));
#endif
        continue;
      }
      const uchar16 pc = convert_uchar16(popcount(c ^ *(__global const ulong16_u*)(r + k0)));
      const uchar16 k = (uchar16)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
      const short16 ks = convert_short16(k) + (short16)((short)k0);
      const uchar16 pad = as_uchar16(convert_char16(ks >= (short16)((short)DISP)));
      *(__global uchar16_u*)(o + k0) = pc & ~pad;
    }
  }
}

/// Select, right view and left-right check of row y (the twin's row order and rules).
/// Sums as signed lanes in the select: every real sum is at most 32512 (8 paths of 64 + 4000),
/// so compares are single signed ones; lanes out of play hold SNONE, above every real sum.
#define SNONE 0x7fff
typedef short16 __attribute__((aligned(2))) short16_u;
#define LDS16(p) (*(__global const short16_u*)(p))
#define STS16(v, p) (*(__global short16_u*)(p) = (v))

inline short hmins16(short16 v) {
  short8 a = min(v.lo, v.hi);
  short4 b = min(a.lo, a.hi);
  short2 c = min(b.lo, b.hi);
  return min(c.x, c.y);
}

/// The row scratch of select_row: masked sums (W x DP), right minima and lanes (W + DP each),
/// best (W), in shorts.
#define SELECT_ROW_SHORTS(w) ((size_t)(w)*DP + 3 * (size_t)((w) + DP))

inline void select_row(__global const ushort* fw, __global const ushort* bw, int w, int uniqueness,
                       int subpixel, int lr_max_diff, __global short* s_row, __global short* raw,
                       int y) {
  __global short* rmin = s_row + (size_t)w * DP;
  __global short* rlane = rmin + w + DP;
  __global short* best = rlane + w + DP;
  const short invalid = (short)((MINDISP - 1) * 16);
  const short16 lane_idx = (short16)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const short16 none = (short16)(SNONE);
  for (int i = 0; i < w + DP; ++i) {
    rmin[i] = SNONE;
    rlane[i] = SNONE;
  }
  for (int x = 0; x < w; ++x) {
    const size_t at = ((size_t)y * w + x) * DP;
    __global short* s = s_row + (size_t)x * DP;
    const int lo = max(0, x - MINDISP - w + 1), hi = min(DISP - 1, x - MINDISP);
    raw[y * w + x] = invalid;
    best[x] = -1;
    if (lo > hi) {
      for (int j = 0; j < NV; ++j) STS16(none, s + j * 16);
      continue;
    }
    // One pass (as the twin): per vector position the smallest sum (vm), its first lane (vi)
    // and the smallest of the others (vs).
    short16 vm = none, vi = none, vs = none;
    for (int j = 0; j < NV; ++j) {
      const short16 idx = lane_idx + (short16)((short)(j * 16));
      const short16 keep = (idx >= (short16)((short)lo)) & (idx <= (short16)((short)hi));
      const short16 sum = as_short16(LD16((fw + at) + j * 16) + LD16((bw + at) + j * 16));
      const short16 v = select(none, sum, keep);
      STS16(v, s + j * 16);
      const short16 lt = v < vm;
      vs = select(min(vs, v), vm, lt);
      vm = select(vm, v, lt);
      vi = select(vi, idx, lt);
    }
    const short sb = hmins16(vm);
    const int kb = hmins16(select(none, vi, vm == (short16)(sb)));
    if (beside_out_of_view(kb, lo, hi)) continue;
    if (uniqueness > 0) {
      // The smallest sum outside kb-1 .. kb+1: at most one of those lanes per vector position.
      const short16 excluded =
          (vi >= (short16)((short)(kb - 1))) & (vi <= (short16)((short)(kb + 1)));
      const int s2 = hmins16(select(vm, vs, excluded));
      if (s2 != SNONE && 100 * s2 <= (100 + uniqueness) * (int)sb) continue;
    }
    best[x] = (short)kb;
    int d16 = (MINDISP + kb) * 16;
    if (subpixel && kb != lo && kb != hi) {
      const int cm = s[kb - 1], cp = s[kb + 1];
      const int n = 16 * (cm - cp), q = 2 * (cm + cp - 2 * (int)sb);
      if (q > 0) {
        const int a = (2 * (int)abs(n) + q) / (2 * q);
        d16 += n < 0 ? -a : a;
      }
    }
    raw[y * w + x] = (short)d16;
  }
  if (lr_max_diff < 0) return;
  for (int x0 = 0; x0 < 16; ++x0)
    for (int x = x0; x < w; x += 16) {
      __global const short* s = s_row + (size_t)x * DP;
      for (int j = 0; j < NV; ++j) {
        const int q = w - 1 - x + j * 16;
        const short16 v = LDS16(s + j * 16), c = LDS16(rmin + q), ck = LDS16(rlane + q);
        const short16 idx = lane_idx + (short16)((short)(j * 16));
        const short16 better = (v < c) | ((v == c) & (idx < ck));
        STS16(select(c, v, better), rmin + q);
        STS16(select(ck, idx, better), rlane + q);
      }
    }
  for (int x = 0; x < w; ++x) {
    const int kb = best[x];
    if (kb < 0) continue;
    const int xr = x - MINDISP - kb;
    if ((int)abs(kb - (int)rlane[w - 1 - MINDISP - xr]) > lr_max_diff) raw[y * w + x] = invalid;
  }
}

__kernel void sgm_disparity_select_rows(__global const ushort* fw, __global const ushort* bw, int w,
                                        int h, int y0, int uniqueness, int subpixel,
                                        int lr_max_diff, __global short* scratch,
                                        __global short* raw) {
  const int y = y0 + get_global_id(0);
  if (y >= h) return;
  select_row(fw, bw, w, uniqueness, subpixel, lr_max_diff,
             scratch + (size_t)get_global_id(0) * SELECT_ROW_SHORTS(w), raw, y);
}

__kernel void sgm_disparity_aggregate_rows(AGGREGATE_ROWS_ARGS(ushort)) {
  AGGREGATE_ROWS_HALF
  // Scratch of this half: line slots (2), then 2 row buffers per vertical path.
  const size_t row_buf = (size_t)2 * (w + 2) * DS;
  __global ushort* line = scratch + (size_t)part * (2 * DS + 3 * row_buf + (size_t)3 * 2 * (w + 2));
  __global ushort* rows = line + 2 * DS;       // vert, diag a, diag b
  __global ushort* mins = rows + 3 * row_buf;  // [path][b][x + 1]
  INIT_HALF_STATE(ushort, SLOT, 16, DP, DS, BIG, 3)
  for (int yi = step0; yi < step1; ++yi) {
    AGGREGATE_ROWS_ROW
    for (int k = 0; k < DISP; ++k) line[DS + 16 + k] = 0;  // slot 1: L = 0 before the row
    ushort line_min = 0;
    int lcur = 0;
    for (int xi = 0; xi < w; ++xi) {
      const int x = forward ? xi : w - 1 - xi;
      const int xb = clamp(x - sx, 0, w - 1), xf = clamp(x + sx, 0, w - 1);
      const int g = img[y * w + x];
      __global const uchar* cx = cost + (size_t)x * DP;
      __global ushort* acc = sums + ((size_t)y * w + x) * DP;
      const int xs[3] = {x, x - sx, x + sx};  // previous columns of vert, diag a, diag b
      const int gs[3] = {img[yp * w + x], img[yp * w + xb], img[yp * w + xf]};
      if (npath == 2) {  // the line and the vertical in one pass over the lanes
        __global ushort* mv = mins;
        ushort m0, m1;
        path_steps2(line + (size_t)(lcur ^ 1) * DS + 16, line_min,
                    (ushort)p2t[abs(g - img[y * w + xb])], line + (size_t)lcur * DS + 16,
                    SLOT(rows, prev, x), mv[prev * (w + 2) + x + 1], (ushort)p2t[abs(g - gs[0])],
                    SLOT(rows, cur, x), cx, (ushort)p1, acc, &m0, &m1);
        line_min = m0;
        mv[cur * (w + 2) + x + 1] = m1;
        lcur ^= 1;
        continue;
      }
      line_min =
          path_step(line + (size_t)(lcur ^ 1) * DS + 16, line_min, cx, (ushort)p1,
                    (ushort)p2t[abs(g - img[y * w + xb])], line + (size_t)lcur * DS + 16, acc, 1);
      for (int v = 0; v < npath - 1; ++v) {
        __global ushort* rb = rows + v * row_buf;
        __global ushort* mv = mins + (size_t)v * 2 * (w + 2);
        mv[cur * (w + 2) + x + 1] =
            path_step(SLOT(rb, prev, xs[v]), mv[prev * (w + 2) + xs[v] + 1], cx, (ushort)p1,
                      (ushort)p2t[abs(g - gs[v])], SLOT(rb, cur, x), acc, 0);
      }
      lcur ^= 1;
    }
    // The other half has done this row in the earlier launch: select it while its sums are hot.
    if (select)
      select_row(sums_fw, sums_bw, w, uniqueness, subpixel, lr_max_diff,
                 sel_scratch + (size_t)part * SELECT_ROW_SHORTS(w), raw, y);
  }
}

/// CPU devices: the 3x3 median of 16 pixels of a row per work-item, in vectors; pixels of the
/// border and the row's last partial group through the per-pixel network.
#define SORT2_V(a, b)                   \
  {                                     \
    const short16 lo = min(v[a], v[b]); \
    v[b] = max(v[a], v[b]);             \
    v[a] = lo;                          \
  }
__kernel void sgm_disparity_median16(__global const short* src, int w, int h, __global short* dst) {
  const int x0 = get_global_id(0) * 16, y = get_global_id(1);
  if (x0 >= w || y >= h) return;
  if (y == 0 || y == h - 1 || x0 == 0 || x0 + 16 > w - 1) {
    for (int x = x0; x < min(x0 + 16, w); ++x) dst[y * w + x] = median_at(src, w, h, x, y);
    return;
  }
  short16 v[9];
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) v[j * 3 + i] = vload16(0, src + (y + j - 1) * w + x0 + i - 1);
  MEDIAN9_NETWORK(SORT2_V)
  vstore16(v[4], 0, dst + y * w + x0);
}

// ---- 8-bit lanes (the twin's Lanes8), where every L fits a byte (P1 + P2 + 64 <= 255): 32
// lanes a vector (ext_vector_type: OpenCL C's own vectors stop at 16), the same L as the
// 16-bit kernel above. A lane's L is at most 64 + P2; the sentinel 255 - P1 sits above it and
// does not wrap with + P1. Slots hold DK8 lanes (D rounded up to 32) with 32 sentinels on each
// side; the costs are read 32 lanes at a time (the buffer has 32 spare bytes at its end).
typedef uchar uchar32 __attribute__((ext_vector_type(32)));
typedef ushort ushort32 __attribute__((ext_vector_type(32)));
typedef uchar32 __attribute__((aligned(1))) uchar32_u;
#define DK8 (((DISP) + 31) / 32 * 32)
#define NV8 (DK8 / 32)
#define DS8 (DK8 + 64)
#define LANE_IDX32                                                                                \
  (uchar32)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, \
            24, 25, 26, 27, 28, 29, 30, 31)
#define LD32B(p) (*(__global const uchar32_u*)(p))
#define ST32B(v, p) (*(__global uchar32_u*)(p) = (v))
#define LANES_DOWN                                                                                \
  31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, \
      55, 56, 57, 58, 59, 60, 61, 62
#define LANES_UP                                                                                 \
  1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, \
      27, 28, 29, 30, 31, 32

inline uchar32 min32(uchar32 a, uchar32 b) {
  return a < b ? a : b;
}

inline uchar hmin32(uchar32 v) {
  const uchar16 a = min(v.lo, v.hi);
  const uchar8 b = min(a.lo, a.hi);
  const uchar4 c = min(b.lo, b.hi);
  const uchar2 d = min(c.lo, c.hi);
  return min(d.x, d.y);
}

/// NP path steps of one pixel (the twin's pixel_paths on 8-bit lanes): out[i] = L_i(p, .) from
/// prev[i] (lane 0 of its slot) with minimum mprev[i]; acc = the sum of the NP paths' L
/// (16-bit, DP lanes); mout[i] = min out[i]. One function per NP, so that the path loops
/// unroll and the vectors stay in registers.
#define PATH_STEPS8(NP)                                                                          \
  __attribute__((always_inline)) inline void path_steps8_##NP(                                   \
      __global const uchar* const* prev, const uchar* mprev, const int* p2e,                     \
      __global uchar* const* out, __global const uchar* cost, uchar p1, __global ushort* acc,    \
      uchar* mout) {                                                                             \
    const uchar sent = (uchar)(255 - p1);                                                        \
    uchar32 mins[NP], before[NP], here[NP], cap[NP];                                             \
    _Pragma("unroll") for (int i = 0; i < NP; ++i) {                                             \
      mins[i] = (uchar32)(sent);                                                                 \
      before[i] = LD32B(prev[i] - 32); /* sentinels */                                           \
      here[i] = LD32B(prev[i]);                                                                  \
      cap[i] = (uchar32)((uchar)min((int)mprev[i] + p2e[i], 255));                               \
    }                                                                                            \
    for (int j = 0; j < NV8; ++j) {                                                              \
      const int o = j * 32;                                                                      \
      const uchar32 c = LD32B(cost + o);                                                         \
      /* Lanes o + k >= D: none but in the last vector. */                                       \
      const int r = DISP - o;                                                                    \
      const uchar32 pad =                                                                        \
          r >= 32 ? (uchar32)(0) : __builtin_astype(LANE_IDX32 >= (uchar32)((uchar)r), uchar32); \
      ushort32 s = (ushort32)(0);                                                                \
      _Pragma("unroll") for (int i = 0; i < NP; ++i) {                                           \
        const uchar32 a = here[i], next = LD32B(prev[i] + o + 32);                               \
        const uchar32 b = __builtin_shufflevector(before[i], a, LANES_DOWN) + p1;                \
        const uchar32 e = __builtin_shufflevector(a, next, LANES_UP) + p1;                       \
        before[i] = a;                                                                           \
        here[i] = next;                                                                          \
        const uchar32 t = min32(min32(a, b), min32(e, cap[i]));                                  \
        const uchar32 l = pad != (uchar32)(0) ? (uchar32)(sent) : c + (t - (uchar32)(mprev[i])); \
        ST32B(l, out[i] + o);                                                                    \
        mins[i] = min32(mins[i], l);                                                             \
        s += __builtin_convertvector(l, ushort32);                                               \
      }                                                                                          \
      ST16(s.lo, acc + o);                                                                       \
      if (o + 16 < DP) ST16(s.hi, acc + o + 16);                                                 \
    }                                                                                            \
    _Pragma("unroll") for (int i = 0; i < NP; ++i) mout[i] = hmin32(mins[i]);                    \
  }
PATH_STEPS8(2)
PATH_STEPS8(4)

/// Slot of column x (-1..W) in an 8-bit row buffer of (W + 2) slots, lane 0 at +32.
#define SLOT8(buf, b, x) ((buf) + ((size_t)(b) * (w + 2) + (size_t)((x) + 1)) * DS8 + 32)

/// One row of a 4-path half (the line and the vertical) on 8-bit lanes, with the line's L kept
/// in registers from one pixel to the next (the twin's aggregate4_bytes): no line slot to store
/// and reload. `vert` is the vertical path's row buffers, `vmins` their minima.
__attribute__((always_inline)) inline void row_line_in_registers8(
    int w, int forward, int y, int yp, int cur, __global const uchar* img,
    __global const uchar* cost, __global uchar* vert, __global uchar* vmins, int p1, const int* p2t,
    __global ushort* sums) {
  const uchar sent = (uchar)(255 - p1);
  const int sx = forward ? 1 : -1, prev = cur ^ 1;
  uchar32 line[NV8], pad[NV8];
#pragma unroll
  for (int j = 0; j < NV8; ++j) {
    const int r = DISP - j * 32;  // lanes j * 32 + k >= D: none but in the last vector
    pad[j] = r >= 32 ? (uchar32)(0) : __builtin_astype(LANE_IDX32 >= (uchar32)((uchar)r), uchar32);
    line[j] = pad[j] != (uchar32)(0) ? (uchar32)(sent) : (uchar32)(0);  // L = 0 before the row
  }
  uchar line_min = 0;
  for (int xi = 0; xi < w; ++xi) {
    const int x = forward ? xi : w - 1 - xi, xb = clamp(x - sx, 0, w - 1);
    const int g = img[y * w + x];
    const uchar m_vert = vmins[prev * (w + 2) + x + 1];
    const uchar32 cap_l = (uchar32)((uchar)min((int)line_min + p2t[abs(g - img[y * w + xb])], 255));
    const uchar32 cap_v = (uchar32)((uchar)min((int)m_vert + p2t[abs(g - img[yp * w + x])], 255));
    __global const uchar* pv = SLOT8(vert, prev, x);
    __global uchar* out = SLOT8(vert, cur, x);
    __global const uchar* c = cost + (size_t)x * DP;
    __global ushort* acc = sums + ((size_t)y * w + x) * DP;
    uchar32 before_v = LD32B(pv - 32), here_v = LD32B(pv);
    uchar32 min_l = (uchar32)(sent), min_v = (uchar32)(sent), next_line[NV8];
#pragma unroll
    for (int j = 0; j < NV8; ++j) {
      const int o = j * 32;
      const uchar32 cst = LD32B(c + o);
      const uchar32 a = line[j], before = j > 0 ? line[j > 0 ? j - 1 : 0] : (uchar32)(sent);
      const uchar32 after = j + 1 < NV8 ? line[j + 1 < NV8 ? j + 1 : j] : (uchar32)(sent);
      const uchar32 tl =
          min32(min32(a, __builtin_shufflevector(before, a, LANES_DOWN) + (uchar)p1),
                min32(__builtin_shufflevector(a, after, LANES_UP) + (uchar)p1, cap_l));
      const uchar32 l0 =
          pad[j] != (uchar32)(0) ? (uchar32)(sent) : cst + (tl - (uchar32)(line_min));
      const uchar32 next_v = LD32B(pv + o + 32);
      const uchar32 tv =
          min32(min32(here_v, __builtin_shufflevector(before_v, here_v, LANES_DOWN) + (uchar)p1),
                min32(__builtin_shufflevector(here_v, next_v, LANES_UP) + (uchar)p1, cap_v));
      before_v = here_v;
      here_v = next_v;
      const uchar32 l1 = pad[j] != (uchar32)(0) ? (uchar32)(sent) : cst + (tv - (uchar32)(m_vert));
      ST32B(l1, out + o);
      min_l = min32(min_l, l0);
      min_v = min32(min_v, l1);
      next_line[j] = l0;
      const ushort32 sum =
          __builtin_convertvector(l0, ushort32) + __builtin_convertvector(l1, ushort32);
      ST16(sum.lo, acc + o);
      if (o + 16 < DP) ST16(sum.hi, acc + o + 16);
    }
#pragma unroll
    for (int j = 0; j < NV8; ++j) line[j] = next_line[j];
    line_min = hmin32(min_l);
    vmins[cur * (w + 2) + x + 1] = hmin32(min_v);
  }
}

/// aggregate_rows on 8-bit lanes (the launcher picks it where every L fits a byte): the same
/// halves, paths and sums.
__kernel void sgm_disparity_aggregate_rows8(AGGREGATE_ROWS_ARGS(uchar)) {
  AGGREGATE_ROWS_HALF
  const uchar sent = (uchar)(255 - p1);
  // Scratch of this half: line slots (2), 2 row buffers per non-line path, their minima.
  const size_t row_buf = (size_t)2 * (w + 2) * DS8;
  __global uchar* line = scratch + (size_t)part * (2 * DS8 + 3 * row_buf + (size_t)3 * 2 * (w + 2));
  __global uchar* rows = line + 2 * DS8;      // vert, diag a, diag b
  __global uchar* mins = rows + 3 * row_buf;  // [path][b][x + 1]
  INIT_HALF_STATE(uchar, SLOT8, 32, DK8, DS8, sent, npath - 1)
  for (int yi = step0; yi < step1; ++yi) {
    AGGREGATE_ROWS_ROW
    if (npath == 2) {
      row_line_in_registers8(w, forward, y, yp, cur, img, cost, rows, mins, p1, p2t, sums);
      if (select)
        select_row(sums_fw, sums_bw, w, uniqueness, subpixel, lr_max_diff,
                   sel_scratch + (size_t)part * SELECT_ROW_SHORTS(w), raw, y);
      continue;
    }
    for (int k = 0; k < DISP; ++k) line[DS8 + 32 + k] = 0;  // slot 1: L = 0 before the row
    uchar line_min = 0;
    int lcur = 0;
    for (int xi = 0; xi < w; ++xi) {
      const int x = forward ? xi : w - 1 - xi;
      const int xb = clamp(x - sx, 0, w - 1), xf = clamp(x + sx, 0, w - 1);
      const int g = img[y * w + x];
      // Previous columns of vert, diag a, diag b.
      const int xs[3] = {x, x - sx, x + sx};
      const int gs[4] = {img[y * w + xb], img[yp * w + x], img[yp * w + xb], img[yp * w + xf]};
      __global const uchar* pv[4];
      __global uchar* out[4];
      uchar mp[4], mo[4];
      int p2e[4];
      pv[0] = line + (size_t)(lcur ^ 1) * DS8 + 32;
      out[0] = line + (size_t)lcur * DS8 + 32;
      mp[0] = line_min;
      for (int v = 0; v < npath - 1; ++v) {
        __global uchar* rb = rows + v * row_buf;
        pv[v + 1] = SLOT8(rb, prev, xs[v]);
        out[v + 1] = SLOT8(rb, cur, x);
        mp[v + 1] = mins[(v * 2 + prev) * (w + 2) + xs[v] + 1];
      }
      for (int v = 0; v < npath; ++v) p2e[v] = p2t[abs(g - gs[v])];
      __global ushort* acc = sums + ((size_t)y * w + x) * DP;
      __global const uchar* cx = cost + (size_t)x * DP;
      if (npath == 2)
        path_steps8_2(pv, mp, p2e, out, cx, (uchar)p1, acc, mo);
      else
        path_steps8_4(pv, mp, p2e, out, cx, (uchar)p1, acc, mo);
      line_min = mo[0];
      for (int v = 0; v < npath - 1; ++v) mins[(v * 2 + cur) * (w + 2) + x + 1] = mo[v + 1];
      lcur ^= 1;
    }
    // The other half has done this row in the earlier launch: select it while its sums are hot.
    if (select)
      select_row(sums_fw, sums_bw, w, uniqueness, subpixel, lr_max_diff,
                 sel_scratch + (size_t)part * SELECT_ROW_SHORTS(w), raw, y);
  }
}

#endif
