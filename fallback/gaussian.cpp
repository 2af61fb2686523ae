// gaussian_blur (CPU): padded rows, a ring of rows-stage rows, cols stage; bands of rows on
// threads (each band recomputes the rows it needs, so the split never changes a value).
#include "gaussian.hpp"

#include <algorithm>

#include "parallel_rows.hpp"
#include "row_ring.hpp"
#include "simd_clones.hpp"

namespace uav::fallback {

int border_index(int p, int n, Border b) {
  if (b == Border::Replicate) return std::min(std::max(p, 0), n - 1);
  if (n == 1) return 0;
  while (p < 0 || p >= n) p = p < 0 ? -p : 2 * n - 2 - p;
  return p;
}

void pad_row(const float* src, int width, int r, Border b, float* pad) {
  for (int x = -r; x < 0; ++x) pad[r + x] = src[border_index(x, width, b)];
  std::copy(src, src + width, pad + r);
  for (int x = width; x < width + r; ++x) pad[r + x] = src[border_index(x, width, b)];
}

UAV_SIMD_CLONES void gaussian_blur_rows(const float* pad, int width, const float* wt, int r,
                                        float* out) {
  const float* c = pad + r;
  const float w0 = wt[0];
  for (int x = 0; x < width; ++x) out[x] = w0 * c[x];
  for (int i = 1; i <= r; ++i) {
    const float wi = wt[i];
    const float* lo = c - i;
    const float* hi = c + i;
    for (int x = 0; x < width; ++x) out[x] += wi * (lo[x] + hi[x]);
  }
}

UAV_SIMD_CLONES void gaussian_blur_cols(const float* const* rows, int width, const float* wt, int r,
                                        float* out) {
  const float* c = rows[r];
  const float w0 = wt[0];
  for (int x = 0; x < width; ++x) out[x] = w0 * c[x];
  for (int i = 1; i <= r; ++i) {
    const float wi = wt[i];
    const float* lo = rows[r - i];
    const float* hi = rows[r + i];
    for (int x = 0; x < width; ++x) out[x] += wi * (lo[x] + hi[x]);
  }
}

namespace {

// Output rows [y0, y1), with the rows-stage rows of the source rows they read in a RowRing.
void blur_band(const cv::Mat& src, cv::Mat& dst, const float* wt, int r, Border b,
               const cv::Mat* prev, cv::Mat* dog, int y0, int y1) {
  const int w = src.cols, h = src.rows;
  RowRing ring(2 * r + 1, w);
  std::vector<float> pad(std::size_t(w) + 2 * r);
  std::vector<const float*> rows(2 * r + 1);
  auto rows_stage = [&](int yy, float* out) {
    pad_row(src.ptr<float>(yy), w, r, b, pad.data());
    gaussian_blur_rows(pad.data(), w, wt, r, out);
  };
  for (int y = y0; y < y1; ++y) {
    for (int j = -r; j <= r; ++j) rows[j + r] = ring.get(border_index(y + j, h, b), rows_stage);
    gaussian_blur_cols(rows.data(), w, wt, r, dst.ptr<float>(y));
    if (dog) subtract_row(dst.ptr<float>(y), prev->ptr<float>(y), w, dog->ptr<float>(y));
  }
}

}  // namespace

UAV_SIMD_CLONES void subtract_row(const float* g, const float* prev, int width, float* dog) {
  for (int x = 0; x < width; ++x) dog[x] = g[x] - prev[x];
}

void gaussian_blur(const cv::Mat& src, cv::Mat& dst, const std::vector<float>& half, Border b,
                   const cv::Mat* prev, cv::Mat* dog) {
  const int r = int(half.size()) - 1;
  parallel_rows(src.rows, double(src.total()) * 2 * (r + 1),
                [&](int y0, int y1) { blur_band(src, dst, half.data(), r, b, prev, dog, y0, y1); });
}

}  // namespace uav::fallback
