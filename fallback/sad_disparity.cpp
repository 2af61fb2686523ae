// sad_disparity (CPU): x-Sobel prefilter, then per row band incremental column sums and a
// sliding box sum over all disparities at once (loops over d vectorise), WTA, checks.
#include "sad_disparity.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <vector>

#include "row_clones.hpp"
#include "subpixel.hpp"
#include "util/parallel.hpp"

namespace uav::fallback {

SadGeometry sad_geometry(int width, int height, const SadParams& p) {
  SadGeometry g;
  g.width = width;
  g.height = height;
  g.r = (p.block_size - 1) / 2;
  g.dmax = p.min_disparity + p.num_disparities - 1;
  g.xlo = g.r + std::max(0, g.dmax);
  g.xhi = width - 1 - g.r + std::min(0, p.min_disparity);
  g.ylo = g.r;
  g.yhi = height - 1 - g.r;
  return g;
}

bool sad_cost_fits_16(const SadParams& p) {
  const long fmax = p.prefilter_cap > 0 ? 2L * p.prefilter_cap : 255L;
  return long(p.block_size) * p.block_size * fmax < 32767L;
}

namespace {

inline int clampi(int v, int lo, int hi) {
  return std::min(std::max(v, lo), hi);
}

inline std::uint8_t absdiff(std::uint8_t a, std::uint8_t b) {
  return std::uint8_t(std::max(a, b) - std::min(a, b));
}

/// Prefilters rows [y0, y1) of `src` into f (and g).
UAV_ROW_CLONES void prefilter_rows(const cv::Mat& src, int cap, cv::Mat& f, cv::Mat* g, int y0,
                                   int y1) {
  const int w = src.cols, h = src.rows, gc = cap > 0 ? cap : 63;
  std::vector<int> s(w);
  for (int y = y0; y < y1; ++y) {
    const std::uint8_t* a = src.ptr<std::uint8_t>(clampi(y - 1, 0, h - 1));
    const std::uint8_t* b = src.ptr<std::uint8_t>(y);
    const std::uint8_t* c = src.ptr<std::uint8_t>(clampi(y + 1, 0, h - 1));
    for (int x = 1; x < w - 1; ++x)
      s[x] = (a[x + 1] - a[x - 1]) + 2 * (b[x + 1] - b[x - 1]) + (c[x + 1] - c[x - 1]);
    for (int x : {0, w - 1}) {
      const int xm = clampi(x - 1, 0, w - 1), xp = clampi(x + 1, 0, w - 1);
      s[x] = (a[xp] - a[xm]) + 2 * (b[xp] - b[xm]) + (c[xp] - c[xm]);
    }
    std::uint8_t* fo = f.ptr<std::uint8_t>(y);
    if (cap > 0)
      for (int x = 0; x < w; ++x) fo[x] = std::uint8_t(std::clamp(s[x], -cap, cap) + cap);
    else
      std::copy(b, b + w, fo);
    if (!g) continue;
    std::uint8_t* go = g->ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) go[x] = std::uint8_t(std::abs(std::clamp(s[x], -gc, gc)));
  }
}

/// Row-band state of the match stage: column sums over the window's rows for every column
/// and lane, the right view's best cost and lane per slot, the left winner per column.
template <class CostT>
class Matcher {
 public:
  static constexpr CostT kMax = std::numeric_limits<CostT>::max();

  Matcher(const cv::Mat& fl, const cv::Mat& fr, const cv::Mat& gl, const SadParams& p,
          const SadGeometry& g)
      : fl_(fl), fr_(fr), gl_(gl), p_(p), g_(g), d_(p.num_disparities), dp_((d_ + 15) / 16 * 16) {
    colsum_.assign(std::size_t(g.sum_cols()) * dp_, 0);
    tcol_.assign(g.sum_cols(), 0);
    cost_.assign(dp_, 0);
    lanes_.resize(dp_);
    std::iota(lanes_.begin(), lanes_.end(), CostT(0));
    cr_.assign(g.right_slots(d_) + dp_, kMax);
    kr_.assign(g.right_slots(d_) + dp_, 0);
    jl_.assign(g.cols(), 0);
  }

  /// Output rows ya..yb (all valid rows), in order.
  void rows(cv::Mat& disp, int ya, int yb) {
    const int r = g_.r;
    for (int y = ya; y <= yb; ++y) {
      if (y == ya)
        for (int yy = y - r; yy <= y + r; ++yy) cost_add_row(yy);
      else
        cost_slide_row(y + r, y - r - 1);
      match_row(disp.ptr<short>(y));
    }
  }

 private:
  /// Stage cost, vertical part: adds row yy's absolute differences to the column sums.
  UAV_ROW_CLONES void cost_add_row(int yy) {
    const std::uint8_t* l = fl_.ptr<std::uint8_t>(yy);
    const std::uint8_t* rr = fr_.ptr<std::uint8_t>(yy);
    const std::uint8_t* gr = gl_.ptr<std::uint8_t>(yy);
    const int xa = g_.xlo - g_.r, n = g_.sum_cols();
    for (int i = 0; i < n; ++i) {
      const int x = xa + i;
      const std::uint8_t lv = l[x];
      const std::uint8_t* rp = rr + (x - g_.dmax);
      CostT* cs = colsum_.data() + std::size_t(i) * dp_;
      for (int j = 0; j < d_; ++j) cs[j] = CostT(cs[j] + absdiff(lv, rp[j]));
      tcol_[i] += gr[x];
    }
  }

  /// Stage cost, vertical part: the window moves down one row (adds yn, drops yo).
  UAV_ROW_CLONES void cost_slide_row(int yn, int yo) {
    const std::uint8_t* ln = fl_.ptr<std::uint8_t>(yn);
    const std::uint8_t* lo = fl_.ptr<std::uint8_t>(yo);
    const std::uint8_t* rn = fr_.ptr<std::uint8_t>(yn);
    const std::uint8_t* ro = fr_.ptr<std::uint8_t>(yo);
    const std::uint8_t* gn = gl_.ptr<std::uint8_t>(yn);
    const std::uint8_t* go = gl_.ptr<std::uint8_t>(yo);
    const int xa = g_.xlo - g_.r, n = g_.sum_cols();
    for (int i = 0; i < n; ++i) {
      const int x = xa + i;
      const std::uint8_t a = ln[x], b = lo[x];
      const std::uint8_t* pn = rn + (x - g_.dmax);
      const std::uint8_t* po = ro + (x - g_.dmax);
      CostT* cs = colsum_.data() + std::size_t(i) * dp_;
      for (int j = 0; j < d_; ++j)
        cs[j] = CostT(CostT(cs[j] - absdiff(b, po[j])) + absdiff(a, pn[j]));
      tcol_[i] += gn[x] - go[x];
    }
  }

  /// Stages cost (horizontal box sum), winner-take-all, uniqueness, texture, sub-pixel and
  /// left-right check for one valid row.
  UAV_ROW_CLONES void match_row(short* out) {
    const int r = g_.r, ncols = g_.cols(), d = d_;
    const short invalid = sad_invalid(p_);
    std::fill(out, out + g_.xlo, invalid);
    std::fill(out + g_.xhi + 1, out + g_.width, invalid);
    std::fill(cr_.begin(), cr_.end(), kMax);
    CostT* cost = cost_.data();
    const CostT* lanes = lanes_.data();
    std::fill(cost, cost + d, CostT(0));
    int tsum = 0;
    for (int i = 0; i < 2 * r; ++i) {
      const CostT* cs = colsum_.data() + std::size_t(i) * dp_;
      for (int j = 0; j < d; ++j) cost[j] = CostT(cost[j] + cs[j]);
      tsum += tcol_[i];
    }
    for (int c = 0; c < ncols; ++c) {
      // Box sum: add column c + 2r, drop column c - 1 (none for the first pixel).
      const CostT* ca = colsum_.data() + std::size_t(c + 2 * r) * dp_;
      const CostT* cb = c > 0 ? colsum_.data() + std::size_t(c - 1) * dp_ : zero_col();
      CostT best = kMax;
      for (int j = 0; j < d; ++j) {
        const CostT v = CostT(CostT(cost[j] - cb[j]) + ca[j]);
        cost[j] = v;
        best = std::min(best, v);
      }
      tsum = (tsum - (c > 0 ? tcol_[c - 1] : 0)) + tcol_[c + 2 * r];
      // Winner: the largest lane of the minimum (= the smallest disparity). Branch-free
      // masks (all ones / zero) so that the loops over d vectorise.
      CostT jb = 0;
      for (int j = 0; j < d; ++j) jb = std::max(jb, CostT(lanes[j] & mask(cost[j] == best)));
      // Second best away from the winner's neighbours.
      CostT second = kMax;
      for (int j = 0; j < d; ++j) {
        const CostT dj = CostT(lanes[j] - jb);
        second = std::min(second, CostT(cost[j] | (mask(dj >= -1 && dj <= 1) & kMax)));
      }
      // The right view's running minimum (slot c + j is right pixel x - d).
      if (p_.lr_max_diff >= 0) {
        CostT* crp = cr_.data() + c;
        CostT* krp = kr_.data() + c;
        for (int j = 0; j < d; ++j) {
          const CostT v = cost[j], lt = mask(v < crp[j]);
          crp[j] = std::min(v, crp[j]);
          krp[j] = CostT((lanes[j] & lt) | (krp[j] & CostT(~lt)));
        }
      }
      jl_[c] = jb;
      out[g_.xlo + c] = decide(best, second, jb, tsum);
    }
    if (p_.lr_max_diff < 0) return;
    for (int c = 0; c < ncols; ++c) {
      const int jb = jl_[c];
      if (out[g_.xlo + c] != invalid && std::abs(jb - int(kr_[c + jb])) > p_.lr_max_diff)
        out[g_.xlo + c] = invalid;
    }
  }

  /// Stages uniqueness, texture and sub-pixel for one pixel: the x16 disparity or invalid.
  short decide(CostT best, CostT second, int jb, int tsum) const {
    const short invalid = sad_invalid(p_);
    if (p_.texture_threshold > 0 && tsum < p_.texture_threshold) return invalid;
    if (p_.uniqueness_ratio > 0 && second != kMax &&
        100 * std::int64_t(second) <= (100 + std::int64_t(p_.uniqueness_ratio)) * best)
      return invalid;
    const int disp16 = (g_.dmax - jb) * 16;
    if (!p_.subpixel || jb == 0 || jb == d_ - 1) return short(disp16);
    return short(disp16 + subpixel_offset(cost_[jb + 1], best, cost_[jb - 1]));
  }

  static CostT mask(bool b) { return CostT(CostT(0) - CostT(b)); }

  const CostT* zero_col() {
    if (zero_.empty()) zero_.assign(dp_, 0);
    return zero_.data();
  }

  const cv::Mat &fl_, &fr_, &gl_;
  const SadParams& p_;
  const SadGeometry& g_;
  const int d_, dp_;
  std::vector<CostT> colsum_, cost_, lanes_, cr_, kr_, jl_, zero_;
  std::vector<int> tcol_;
};

}  // namespace

void sad_disparity_prefilter(const cv::Mat& src, int cap, cv::Mat& f, cv::Mat* g) {
  f.create(src.size(), CV_8UC1);
  if (g) g->create(src.size(), CV_8UC1);
  prefilter_rows(src, cap, f, g, 0, src.rows);
}

void sad_disparity_match(const cv::Mat& fl, const cv::Mat& fr, const cv::Mat& gl,
                         const SadParams& p, cv::Mat& disparity, int y0, int y1) {
  const SadGeometry g = sad_geometry(fl.cols, fl.rows, p);
  const short invalid = sad_invalid(p);
  const int ya = std::max(y0, g.ylo), yb = std::min(y1 - 1, g.yhi);
  for (int y = y0; y < y1; ++y)
    if (g.empty() || y < ya || y > yb) disparity.row(y).setTo(invalid);
  if (g.empty() || ya > yb) return;
  if (sad_cost_fits_16(p))
    Matcher<std::int16_t>(fl, fr, gl, p, g).rows(disparity, ya, yb);
  else
    Matcher<std::int32_t>(fl, fr, gl, p, g).rows(disparity, ya, yb);
}

void sad_disparity(const cv::Mat& left, const cv::Mat& right, cv::Mat& disparity,
                   const SadParams& p) {
  // Prefiltered images, kept between calls on this thread (fresh pages cost more than the
  // prefilter itself on small frames). Named by reference so that the bands on other threads
  // see this thread's images.
  thread_local cv::Mat kept_fl, kept_fr, kept_gl;
  cv::Mat &fl = kept_fl, &fr = kept_fr, &gl = kept_gl;
  fl.create(left.size(), CV_8UC1);
  fr.create(left.size(), CV_8UC1);
  gl.create(left.size(), CV_8UC1);
  const int threads = util::parallel_threads(), rows = left.rows;
  // The prefilter is cheap: below ~200k pixels a fork/join costs more than it saves.
  const int prefilter_bands = left.total() < 200000 ? 1 : std::min(threads, rows / 64);
  util::parallel_bands(rows, prefilter_bands, [&](int y0, int y1) {
    prefilter_rows(left, p.prefilter_cap, fl, &gl, y0, y1);
    prefilter_rows(right, p.prefilter_cap, fr, nullptr, y0, y1);
  });
  // Two bands per thread balance the load; each band restarts its column sums (block_size
  // rows), so bands stay at least 32 rows high.
  util::parallel_bands(rows, std::min(2 * threads, rows / 32), [&](int y0, int y1) {
    sad_disparity_match(fl, fr, gl, p, disparity, y0, y1);
  });
}

}  // namespace uav::fallback
