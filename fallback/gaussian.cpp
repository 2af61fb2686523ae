// gaussian_blur (CPU): padded rows, a ring of rows-stage rows, cols stage; bands of rows on
// threads (each band recomputes the rows it needs, so the split never changes a value).
#include "gaussian.hpp"

#include <algorithm>
#include <cstring>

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

namespace {

typedef float Lanes8 __attribute__((vector_size(8 * sizeof(float))));
constexpr int kTile = 32;  // floats summed in registers at once (4 vectors of 8)

// out[x] = wt[0] c[x] + wt[1] (lo(1)[x] + hi(1)[x]) + ... + wt[r] (lo(r)[x] + hi(r)[x]), added
// left to right: the same operations in the same order as one pass over the row per tap, but
// each tile of kTile sums stays in registers across the taps instead of being stored and
// reloaded r times.
template <class Lo, class Hi>
inline __attribute__((always_inline)) void blur_taps(const float* c, Lo lo, Hi hi, int width,
                                                     const float* wt, int r, float* out) {
  constexpr std::size_t kV = sizeof(Lanes8);
  int x0 = 0;
  for (; x0 + kTile <= width; x0 += kTile) {
    Lanes8 a0, a1, a2, a3, b0, b1, b2, b3;
    std::memcpy(&a0, c + x0, kV);
    std::memcpy(&a1, c + x0 + 8, kV);
    std::memcpy(&a2, c + x0 + 16, kV);
    std::memcpy(&a3, c + x0 + 24, kV);
    Lanes8 s0 = wt[0] * a0, s1 = wt[0] * a1, s2 = wt[0] * a2, s3 = wt[0] * a3;
    for (int i = 1; i <= r; ++i) {
      const float* l = lo(i) + x0;
      const float* h = hi(i) + x0;
      std::memcpy(&a0, l, kV);
      std::memcpy(&a1, l + 8, kV);
      std::memcpy(&a2, l + 16, kV);
      std::memcpy(&a3, l + 24, kV);
      std::memcpy(&b0, h, kV);
      std::memcpy(&b1, h + 8, kV);
      std::memcpy(&b2, h + 16, kV);
      std::memcpy(&b3, h + 24, kV);
      const float w = wt[i];
      s0 += w * (a0 + b0);
      s1 += w * (a1 + b1);
      s2 += w * (a2 + b2);
      s3 += w * (a3 + b3);
    }
    std::memcpy(out + x0, &s0, kV);
    std::memcpy(out + x0 + 8, &s1, kV);
    std::memcpy(out + x0 + 16, &s2, kV);
    std::memcpy(out + x0 + 24, &s3, kV);
  }
  for (; x0 + 8 <= width; x0 += 8) {
    Lanes8 a, b;
    std::memcpy(&a, c + x0, kV);
    Lanes8 s = wt[0] * a;
    for (int i = 1; i <= r; ++i) {
      std::memcpy(&a, lo(i) + x0, kV);
      std::memcpy(&b, hi(i) + x0, kV);
      s += wt[i] * (a + b);
    }
    std::memcpy(out + x0, &s, kV);
  }
  for (int x = x0; x < width; ++x) {
    float s = wt[0] * c[x];
    for (int i = 1; i <= r; ++i) s += wt[i] * (lo(i)[x] + hi(i)[x]);
    out[x] = s;
  }
}

}  // namespace

UAV_SIMD_CLONES void gaussian_blur_rows(const float* pad, int width, const float* wt, int r,
                                        float* out) {
  const float* c = pad + r;
  blur_taps(
      c, [c](int i) { return c - i; }, [c](int i) { return c + i; }, width, wt, r, out);
}

UAV_SIMD_CLONES void gaussian_blur_cols(const float* const* rows, int width, const float* wt, int r,
                                        float* out) {
  blur_taps(
      rows[r], [rows, r](int i) { return rows[r - i]; }, [rows, r](int i) { return rows[r + i]; },
      width, wt, r, out);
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
