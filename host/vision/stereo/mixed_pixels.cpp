#include "stereo/mixed_pixels.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "fallback/simd_clones.hpp"

namespace uav::stereo {

namespace {

constexpr int kMinGap = 8;  // half a pixel (x16): finer steps are sub-pixel quantisation

/// Walks from index `at` along `base` (element stride `stride`, `count` elements) in
/// direction `dir` up to `reach` pixels, through values within `gap` of d, to the first jump
/// larger than `gap`. Returns its direction (+1 to a larger disparity, -1 to a smaller one,
/// 0 for none) and sets `steps` to the pixels walked to it.
inline int jump_sign(const short* base, std::ptrdiff_t stride, int at, int dir, int reach,
                     int count, int d, float gap, int invalid, int& steps) {
  int prev = d;
  for (int i = 1; i <= reach; ++i) {
    const int j = at + i * dir;
    if (j < 0 || j >= count) return 0;
    const int v = base[std::ptrdiff_t(j) * stride];
    if (v <= invalid) return 0;
    steps = i;
    if (float(v - prev) > gap) return +1;
    if (float(prev - v) > gap) return -1;
    if (float(std::abs(v - d)) > gap) return 0;  // drifted off the strip without a jump
    prev = v;
  }
  return 0;
}

/// The pixel at `at` lies on a strip at most `reach` wide with jumps of opposite sense at
/// both ends.
inline bool on_strip(const short* base, std::ptrdiff_t stride, int at, int reach, int count, int d,
                     float gap, int invalid) {
  int back = 0, ahead = 0;
  const int a = jump_sign(base, stride, at, -1, reach, count, d, gap, invalid, back);
  if (!a) return false;
  const int b = jump_sign(base, stride, at, +1, reach, count, d, gap, invalid, ahead);
  return b == -a && back + ahead - 1 <= reach;
}

/// 1 where two valid neighbours differ by more than the smallest gap.
inline int big_step(int a, int b, int invalid) {
  return (a > invalid) & (b > invalid) & (std::abs(a - b) > kMinGap);
}

/// next[x] = prev[x] + big_step(a[x], b[x]) over n pixels (in vectors).
UAV_SIMD_CLONES void add_steps(const short* a, const short* b, const int* prev, int n, int invalid,
                               int* next) {
  for (int x = 0; x < n; ++x) next[x] = prev[x] + big_step(a[x], b[x], invalid);
}

/// maybe[x] for x_lo <= x < x_hi, where both reaches stay inside the image (in vectors): bit 0
/// when the row has a step within reach_x on both sides (rs: the row's prefix counts), bit 1
/// when the column has one within reach_y above and below (the running counts of the rows
/// reach_y above, at and reach_y below).
UAV_SIMD_CLONES void maybe_inside(const int* rs, const int* above, const int* here,
                                  const int* below, int reach_x, int x_lo, int x_hi,
                                  std::uint8_t* maybe) {
  for (int x = x_lo; x < x_hi; ++x)
    maybe[x] = std::uint8_t(((rs[x] - rs[x - reach_x] > 0) & (rs[x + reach_x] - rs[x] > 0)) |
                            (((here[x] - above[x] > 0) & (below[x] - here[x] > 0)) << 1));
}

}  // namespace

cv::Mat mixed_pixel_mask(const cv::Mat& in, double ratio, int reach_x, int reach_y, short invalid) {
  CV_Assert(in.type() == CV_16SC1);
  const int w = in.cols, h = in.rows;
  cv::Mat mask(in.size(), CV_8UC1, cv::Scalar(0));
  if (!(ratio > 0) || h < 3 || w < 3 || reach_x < 1 || reach_y < 1) return mask;
  const std::ptrdiff_t stride = std::ptrdiff_t(in.step1());
  const float r = float(ratio);
  // A pixel can only be flagged with a step larger than the smallest gap within reach on
  // both sides: counts of such steps (prefix sums along rows, running sums down columns)
  // leave the walks to the few pixels near a depth edge.
  std::vector<int> row_steps(std::size_t(w) + 1);
  std::vector<std::uint8_t> maybe(static_cast<std::size_t>(w));
  // [y][x]: steps above row y (row 0: none; rows 1 .. h - 1 each written once). Scratch of
  // this thread, named by a reference (the mask is made on either thread).
  thread_local std::vector<int> col_steps_kept, row_flags_kept;
  std::vector<int>& col_steps = col_steps_kept;
  std::vector<int>& row_flags = row_flags_kept;
  col_steps.resize(std::size_t(w) * std::size_t(h));
  std::fill(col_steps.begin(), col_steps.begin() + w, 0);
  row_flags.assign(std::size_t(w), 0);  // the zeros that start each row's steps
  for (int y = 0; y + 1 < h; ++y)
    add_steps(in.ptr<short>(y), in.ptr<short>(y + 1), col_steps.data() + std::size_t(y) * w, w,
              invalid, col_steps.data() + std::size_t(y + 1) * w);
  auto col_count = [&](int x, int y0, int y1) {  // steps between rows y0..y1 (pairs y, y + 1)
    y0 = std::max(y0, 0);
    y1 = std::min(y1, h - 1);
    if (y1 <= y0) return 0;
    return col_steps[std::size_t(y1) * w + x] - col_steps[std::size_t(y0) * w + x];
  };
  for (int y = 0; y < h; ++y) {
    const short* row = in.ptr<short>(y);
    uchar* out = mask.ptr<uchar>(y);
    // Each pair's step (in vectors, into the zeros' row: w - 1 pairs), then their prefix sums.
    std::fill(row_flags.begin(), row_flags.end(), 0);
    add_steps(row, row + 1, row_flags.data(), w - 1, invalid, row_flags.data());
    row_steps[0] = 0;
    for (int x = 0; x < w; ++x)
      row_steps[std::size_t(x) + 1] = row_steps[std::size_t(x)] + row_flags[std::size_t(x)];
    auto row_count = [&](int x0, int x1) {  // steps between columns x0..x1 (pairs x, x + 1)
      x0 = std::max(x0, 0);
      x1 = std::min(x1, w - 1);
      return x1 > x0 ? row_steps[std::size_t(x1)] - row_steps[std::size_t(x0)] : 0;
    };
    // Which pixels may lie on a strip (bit 0 across the row, bit 1 down the column): without
    // clamps (in vectors) where both reaches stay inside the image.
    auto maybe_at = [&](int x) {
      return (row_count(x - reach_x, x) > 0 && row_count(x, x + reach_x) > 0 ? 1 : 0) |
             (col_count(x, y - reach_y, y) > 0 && col_count(x, y, y + reach_y) > 0 ? 2 : 0);
    };
    const int x_lo = std::min(reach_x, w), x_hi = std::max(x_lo, w - 1 - reach_x);
    if (y >= reach_y && y + reach_y <= h - 1) {
      const int* above = col_steps.data() + std::size_t(y - reach_y) * w;
      const int* here = col_steps.data() + std::size_t(y) * w;
      const int* below = col_steps.data() + std::size_t(y + reach_y) * w;
      maybe_inside(row_steps.data(), above, here, below, reach_x, x_lo, x_hi, maybe.data());
    } else {
      for (int x = x_lo; x < x_hi; ++x) maybe[std::size_t(x)] = std::uint8_t(maybe_at(x));
    }
    for (int x = 0; x < x_lo; ++x) maybe[std::size_t(x)] = std::uint8_t(maybe_at(x));
    for (int x = x_hi; x < w; ++x) maybe[std::size_t(x)] = std::uint8_t(maybe_at(x));
    for (int x = 0; x < w; ++x) {
      if (!maybe[std::size_t(x)]) continue;
      const int d = row[x];
      if (d <= invalid || d <= 0) continue;
      const bool maybe_x = maybe[std::size_t(x)] & 1, maybe_y = maybe[std::size_t(x)] & 2;
      const float gap = std::max(r * float(d), float(kMinGap));
      const bool mixed =
          (maybe_x && on_strip(row, 1, x, reach_x, w, d, gap, invalid)) ||
          (maybe_y && on_strip(in.ptr<short>(0) + x, stride, y, reach_y, h, d, gap, invalid));
      if (mixed) out[x] = 255;
    }
  }
  return mask;
}

}  // namespace uav::stereo
