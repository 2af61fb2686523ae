// band_masks (CPU): per band, the kernel's stages (rows inside erode, then dilate) streamed row
// by row through rings of rows (erode writes the mask, dilate works in place on it), so every
// pass stays in cache.
#include "band_mask.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "row_ops.hpp"
#include "util/parallel.hpp"

namespace uav::fallback {

namespace {

using u8 = std::uint8_t;

// n rows of w bytes; row q lives in slot q % n.
class RowRing {
 public:
  RowRing(int n, int w) : n_(n), w_(w), buf_(std::size_t(n) * w) {}
  u8* operator[](int q) { return buf_.data() + std::size_t(q % n_) * w_; }

 private:
  int n_, w_;
  std::vector<u8> buf_;
};

inline int clampi(int v, int n) {
  return std::min(std::max(v, 0), n - 1);
}

// Replicates row[0] into ext[0..lo) and row[w-1] into ext[lo+w .. lo+w+hi); row sits at ext+lo.
void pad_replicate(u8* ext, int w, int lo, int hi) {
  std::fill(ext, ext + lo, ext[lo]);
  std::fill(ext + lo + w, ext + lo + w + hi, ext[lo + w - 1]);
}

// dst[x] = op over ext[x .. x + n - 1] (n <= 31).
template <class Op>
void window_row(const u8* ext, int w, int n, Op op, u8* dst) {
  const u8* taps[31];
  for (int i = 0; i < n; ++i) taps[i] = ext + i;
  combine_rows(dst, taps, n, w, op);
}

// dst[x] = op over rows lo..hi of `ring` (at most 15 rows).
template <class Op>
void window_rows(RowRing& ring, int lo, int hi, int w, Op op, u8* dst) {
  const u8* rows[15];
  for (int q = lo; q <= hi; ++q) rows[q - lo] = ring[q];
  combine_rows(dst, rows, hi - lo + 1, w, op);
}

// Stage rows: cnt[x] = #{ i in -r..r : 0 < z[clamp(x + i)] < t } (0..2r+1). The kernel tests
// the float's bits instead, which decides every value the same way.
void band_mask_rows(const float* __restrict__ z, int w, float t, int r, u8* __restrict__ ext,
                    u8* cnt) {
  for (int x = 0; x < w; ++x) ext[r + x] = u8((z[x] > 0.0f) & (z[x] < t));
  pad_replicate(ext, w, r, r);
  window_row(ext, w, 2 * r + 1, AddOp{}, cnt);
}

// Stage erode: s = sum_{j=-r..r} cnt[clamp(q + j)] (running), m2 = s >= cmin ? 255 : 0,
// ev[y] = min m2[y - ea .. y + eb] clipped; ev is written into `out`.
void band_mask_erode(const cv::Mat& depth, float t, const BandMaskShape& s, cv::Mat& out) {
  const int w = depth.cols, h = depth.rows, r = s.r;
  RowRing cnt(2 * r + 2, w), m2(s.ea + s.eb + 1, w);
  std::vector<u8> ext(std::size_t(w) + 2 * r);
  std::vector<std::uint16_t> sum(w, 0);
  int next_cnt = 0, next_m2 = 0;
  auto cnt_row = [&](int q) {
    for (; next_cnt <= q; ++next_cnt)
      band_mask_rows(depth.ptr<float>(next_cnt), w, t, r, ext.data(), cnt[next_cnt]);
    return cnt[q];
  };
  auto make_m2 = [&](int q) {
    std::uint16_t* __restrict__ acc = sum.data();
    if (q == 0) {
      for (int j = -r; j <= r; ++j) {
        const u8* c = cnt_row(clampi(j, h));
        for (int x = 0; x < w; ++x) acc[x] = std::uint16_t(acc[x] + c[x]);
      }
    } else {
      const u8* add = cnt_row(clampi(q + r, h));
      const u8* sub = cnt[clampi(q - r - 1, h)];
      for (int x = 0; x < w; ++x) acc[x] = std::uint16_t(acc[x] + add[x] - sub[x]);
    }
    u8* __restrict__ m = m2[q];
    const std::uint16_t cmin = std::uint16_t(s.cmin);
    for (int x = 0; x < w; ++x) m[x] = u8(-int(acc[x] >= cmin));
  };
  for (int y = 0; y < h; ++y) {
    const int lo = std::max(y - s.ea, 0), hi = std::min(y + s.eb, h - 1);
    for (; next_m2 <= hi; ++next_m2) make_m2(next_m2);
    window_rows(m2, lo, hi, w, MinOp{}, out.ptr<u8>(y));
  }
}

// Stage dilate, in place on `m` (holding ev): per row m3 = min ev[x - ea .. x + eb] and
// dh = max m3[x - da .. x + db] (clipped, through replicated padding), then
// m[y] = max dh[y - da .. y + db] clipped. Row y is written only after every dh it feeds.
void band_mask_dilate(cv::Mat& m, const BandMaskShape& s) {
  const int w = m.cols, h = m.rows;
  RowRing dh(s.da + s.db + 1, w);
  std::vector<u8> ext_e(std::size_t(w) + s.ea + s.eb), ext_d(std::size_t(w) + s.da + s.db);
  int next = 0;
  for (int y = 0; y < h; ++y) {
    const int lo = std::max(y - s.da, 0), hi = std::min(y + s.db, h - 1);
    for (; next <= hi; ++next) {
      std::memcpy(ext_e.data() + s.ea, m.ptr<u8>(next), w);
      pad_replicate(ext_e.data(), w, s.ea, s.eb);
      window_row(ext_e.data(), w, s.ea + s.eb + 1, MinOp{}, ext_d.data() + s.da);
      pad_replicate(ext_d.data(), w, s.da, s.db);
      window_row(ext_d.data(), w, s.da + s.db + 1, MaxOp{}, dh[next]);
    }
    window_rows(dh, lo, hi, w, MaxOp{}, m.ptr<u8>(y));
  }
}

}  // namespace

int band_mask_count_threshold(int k, int thr) {
  const float scale = 1.0f / float(k * k);
  for (int c = 0; c <= k * k; ++c)
    if (int(std::uint8_t(float(255 * c) * scale + 0.5f)) >= thr) return c;
  return k * k + 1;
}

BandMaskShape band_mask_shape(const BandMaskParams& p) {
  BandMaskShape s{};
  s.r = (p.mean_ksize - 1) / 2;
  s.cmin = band_mask_count_threshold(p.mean_ksize, p.mean_threshold);
  s.ea = p.erode_ksize / 2;
  s.eb = p.erode_ksize - 1 - s.ea;
  s.da = p.dilate_ksize / 2;
  s.db = p.dilate_ksize - 1 - s.da;
  return s;
}

void band_masks(const cv::Mat& depth, const std::vector<float>& max_distances_m,
                std::vector<cv::Mat>& masks, const BandMaskParams& p) {
  const BandMaskShape s = band_mask_shape(p);
  // Bands are independent: one task each.
  const int n = int(max_distances_m.size());
  util::parallel_bands(n, n, [&](int b0, int b1) {
    for (int b = b0; b < b1; ++b) {
      band_mask_erode(depth, max_distances_m[std::size_t(b)], s, masks[std::size_t(b)]);
      band_mask_dilate(masks[std::size_t(b)], s);
    }
  });
}

}  // namespace uav::fallback
