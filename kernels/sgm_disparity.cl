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
#define INVALID_COST 64
// Lanes left out of a step: above every real L and S, and +P1 does not wrap (as the twin).
#define BIG 0x7fff
#define DS (DP + 2 * VEC)

/// Census code of pixel (x, y) (window CW x CH, replicate border, first offset highest).
__kernel void sgm_disparity_census(__global const uchar* img, int w, int h,
                                   __global ulong* codes) {
  const int x = get_global_id(0), y = get_global_id(1);
  if (x >= w || y >= h) return;
  const int rw = (CW - 1) / 2, rh = (CH - 1) / 2;
  const int c = img[y * w + x];
  ulong code = 0;
  for (int j = -rh; j <= rh; ++j) {
    const int yy = border_replicate(y + j, h);
    for (int i = -rw; i <= rw; ++i) {
      if (j == 0 && i == 0) continue;
      code = (code << 1) | (ulong)(img[yy * w + border_replicate(x + i, w)] < c);
    }
  }
  codes[y * w + x] = code;
}

/// P2' of a step between grey levels a and b.
inline int p2_effective(int p1, int p2, int g, int a, int b) {
  if (g <= 0) return p2;
  return max(p1, p2 * g / (g + (int)abs(a - b)));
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
                                      int nlines, int p1, int p2, int p2_edge, int first,
                                      __global ushort* sums) {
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
    const int lo = max(0, x - MINDISP - w + 1), hi = min(DISP - 1, x - MINDISP);
    for (int k = 0; k < DP; ++k) {
      const int xr = clamp(x - MINDISP - k, 0, w - 1);
      const ushort pc = (ushort)popcount(c ^ cr[p.y * w + xr]);
      cost[k] = k >= DISP ? 0 : (k >= lo && k <= hi) ? pc : INVALID_COST;
    }
    const int g = img[pix];
    const ushort p2e = (ushort)p2_effective(p1, p2, p2_edge, g, gprev);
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

/// 3x3 median (the twin's exchange network; border pixels copied).
__kernel void sgm_disparity_median(__global const short* src, int w, int h,
                                   __global short* dst) {
  const int x = get_global_id(0), y = get_global_id(1);
  if (x >= w || y >= h) return;
  if (x == 0 || y == 0 || x == w - 1 || y == h - 1) {
    dst[y * w + x] = src[y * w + x];
    return;
  }
  short v[9];
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) v[j * 3 + i] = src[(y + j - 1) * w + x + i - 1];
  sort2(&v[1], &v[2]);
  sort2(&v[4], &v[5]);
  sort2(&v[7], &v[8]);
  sort2(&v[0], &v[1]);
  sort2(&v[3], &v[4]);
  sort2(&v[6], &v[7]);
  sort2(&v[1], &v[2]);
  sort2(&v[4], &v[5]);
  sort2(&v[7], &v[8]);
  sort2(&v[0], &v[3]);
  sort2(&v[5], &v[8]);
  sort2(&v[4], &v[7]);
  sort2(&v[3], &v[6]);
  sort2(&v[1], &v[4]);
  sort2(&v[2], &v[5]);
  sort2(&v[4], &v[7]);
  sort2(&v[4], &v[2]);
  sort2(&v[6], &v[4]);
  sort2(&v[4], &v[2]);
  dst[y * w + x] = v[4];
}
