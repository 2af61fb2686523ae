// harris_response / harris_nms (CPU): the kernels' stages row by row, in bands of rows on
// threads, each band computing every row it needs itself.
#include "harris.hpp"

#include <algorithm>

#include "gaussian.hpp"
#include "parallel_rows.hpp"
#include "row_ring.hpp"
#include "simd_clones.hpp"
#include "uav/gaussian.hpp"

namespace uav::fallback {

UAV_SIMD_CLONES void harris_response_gradients(const float* up, const float* row, const float* dn,
                                               int width, float* xx, float* xy, float* yy) {
  auto put = [&](int x, float ix, float iy) {
    xx[x] = ix * ix;
    xy[x] = ix * iy;
    yy[x] = iy * iy;
  };
  for (int x = 1; x < width - 1; ++x)
    put(x, 0.5f * (row[x + 1] - row[x - 1]), 0.5f * (dn[x] - up[x]));
  for (int x : {0, width - 1}) {
    const int xm = border_index(x - 1, width, Border::Replicate);
    const int xp = border_index(x + 1, width, Border::Replicate);
    put(x, 0.5f * (row[xp] - row[xm]), 0.5f * (dn[x] - up[x]));
  }
}

UAV_SIMD_CLONES void harris_response_sobel(const float* up, const float* row, const float* dn,
                                           int width, float scale, float* xx, float* xy,
                                           float* yy) {
  auto put = [&](int x, int xm, int xp) {
    const float dx = ((up[xp] - up[xm]) + 2.0f * (row[xp] - row[xm]) + (dn[xp] - dn[xm])) * scale;
    const float dy = ((dn[xm] - up[xm]) + 2.0f * (dn[x] - up[x]) + (dn[xp] - up[xp])) * scale;
    xx[x] = dx * dx;
    xy[x] = dx * dy;
    yy[x] = dy * dy;
  };
  for (int x = 1; x < width - 1; ++x) put(x, x - 1, x + 1);
  for (int x : {0, width - 1})
    put(x, border_index(x - 1, width, Border::Reflect101),
        border_index(x + 1, width, Border::Reflect101));
}

UAV_SIMD_CLONES void harris_response_box_rows(const float* pad, int width, int lo, int hi,
                                              int pad_r, float* out) {
  const float* c = pad + pad_r;
  for (int x = 0; x < width; ++x) out[x] = c[x + lo];
  for (int i = lo + 1; i <= hi; ++i)
    for (int x = 0; x < width; ++x) out[x] += c[x + i];
}

UAV_SIMD_CLONES void harris_score(const float* a, const float* b, const float* c, int width,
                                  float k, bool harmonic, float* out) {
  if (harmonic) {
    for (int x = 0; x < width; ++x) {
      const float det = a[x] * c[x] - b[x] * b[x], tr = a[x] + c[x];
      out[x] = tr == 0.0f ? 0.0f : det / tr;
    }
    return;
  }
  for (int x = 0; x < width; ++x) {
    const float det = a[x] * c[x] - b[x] * b[x], tr = a[x] + c[x];
    out[x] = det - k * (tr * tr);
  }
}

namespace {

UAV_SIMD_CLONES void add_row(const float* q, int n, float* acc) {
  for (int x = 0; x < n; ++x) acc[x] += q[x];
}

// Harris / HarmonicMean on output rows [y0, y1) of the smoothed image l: a ring of
// rows-stage rows of the three product planes, then the cols stage and the response.
void gauss_band(const cv::Mat& l, cv::Mat& dst, const std::vector<float>& half, float k,
                bool harmonic, int y0, int y1) {
  const int w = l.cols, h = l.rows, r = int(half.size()) - 1;
  const std::size_t sw = w;
  RowRing ring(2 * r + 1, 3 * sw);
  std::vector<float> prod(3 * sw), pad(sw + 2 * r), cols(3 * sw);
  std::vector<const float*> rows(2 * r + 1), slot(2 * r + 1);
  auto rows_stage = [&](int yy, float* out) {
    const float* up = l.ptr<float>(border_index(yy - 1, h, Border::Replicate));
    const float* dn = l.ptr<float>(border_index(yy + 1, h, Border::Replicate));
    harris_response_gradients(up, l.ptr<float>(yy), dn, w, prod.data(), prod.data() + sw,
                              prod.data() + 2 * sw);
    for (int p = 0; p < 3; ++p) {
      pad_row(prod.data() + p * sw, w, r, Border::Replicate, pad.data());
      gaussian_blur_rows(pad.data(), w, half.data(), r, out + p * sw);
    }
  };
  for (int y = y0; y < y1; ++y) {
    for (int j = -r; j <= r; ++j)
      slot[j + r] = ring.get(border_index(y + j, h, Border::Replicate), rows_stage);
    for (int p = 0; p < 3; ++p) {
      for (int j = 0; j <= 2 * r; ++j) rows[j] = slot[j] + p * sw;
      gaussian_blur_cols(rows.data(), w, half.data(), r, cols.data() + p * sw);
    }
    harris_score(cols.data(), cols.data() + sw, cols.data() + 2 * sw, w, k, harmonic,
                 dst.ptr<float>(y));
  }
}

// OpenCV mode on output rows [y0, y1): a ring of box-rows rows of the Sobel products, then
// column box sums and the response.
void box_band(const cv::Mat& src, cv::Mat& dst, int block, float k, int y0, int y1) {
  const int w = src.cols, h = src.rows, lo = -(block / 2), hi = block - 1 - block / 2;
  const int m = std::max(-lo, hi);
  const std::size_t sw = w;
  const float scale = 1.0f / float(4 * block);
  RowRing ring(2 * m + 1, 3 * sw);
  std::vector<float> prod(3 * sw), pad(sw + 2 * m), cols(3 * sw);
  auto rows_stage = [&](int yy, float* out) {
    const float* up = src.ptr<float>(border_index(yy - 1, h, Border::Reflect101));
    const float* dn = src.ptr<float>(border_index(yy + 1, h, Border::Reflect101));
    harris_response_sobel(up, src.ptr<float>(yy), dn, w, scale, prod.data(), prod.data() + sw,
                          prod.data() + 2 * sw);
    for (int p = 0; p < 3; ++p) {
      pad_row(prod.data() + p * sw, w, m, Border::Reflect101, pad.data());
      harris_response_box_rows(pad.data(), w, lo, hi, m, out + p * sw);
    }
  };
  for (int y = y0; y < y1; ++y) {
    const float* first = ring.get(border_index(y + lo, h, Border::Reflect101), rows_stage);
    std::copy(first, first + 3 * sw, cols.begin());
    for (int j = lo + 1; j <= hi; ++j)
      add_row(ring.get(border_index(y + j, h, Border::Reflect101), rows_stage), 3 * w, cols.data());
    harris_score(cols.data(), cols.data() + sw, cols.data() + 2 * sw, w, k, false,
                 dst.ptr<float>(y));
  }
}

// The tie rule of uav::harris_nms at (x, y), as kernels/harris.cl's nms_is_max.
bool is_max(const cv::Mat& r, int x, int y, float threshold) {
  const float c = r.at<float>(y, x);
  if (!(c > threshold)) return false;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if ((dx == 0 && dy == 0) || xx < 0 || xx >= r.cols || yy < 0 || yy >= r.rows) continue;
      const float v = r.at<float>(yy, xx);
      const bool before = dy < 0 || (dy == 0 && dx < 0);
      if (before ? !(c >= v) : !(c > v)) return false;
    }
  return true;
}

// is_max at column x of `row` at least 1 px inside the image (rows up and dn around it): the
// same tie rule without the bounds tests.
inline bool is_max_inside(const float* up, const float* row, const float* dn, int x) {
  const float c = row[x];
  return c >= up[x - 1] && c >= up[x] && c >= up[x + 1] && c >= row[x - 1] && c > row[x + 1] &&
         c > dn[x - 1] && c > dn[x] && c > dn[x + 1];
}

}  // namespace

void harris_response(const cv::Mat& src, cv::Mat& dst, const HarrisParams& p) {
  const float k = float(p.k);
  if (p.mode == HarrisMode::OpenCV) {
    parallel_rows(src.rows, double(src.total()) * (20 + 6 * p.block_size),
                  [&](int y0, int y1) { box_band(src, dst, p.block_size, k, y0, y1); });
    return;
  }
  const std::vector<float> fd = gaussian_kernel(p.sigma_d), fi = gaussian_kernel(p.sigma_i);
  cv::Mat l(src.size(), CV_32FC1);
  gaussian_blur(src, l, {fd.begin() + fd.size() / 2, fd.end()}, Border::Replicate);
  const std::vector<float> half(fi.begin() + fi.size() / 2, fi.end());
  const bool harmonic = p.mode == HarrisMode::HarmonicMean;
  parallel_rows(src.rows, double(src.total()) * 12 * half.size(),
                [&](int y0, int y1) { gauss_band(l, dst, half, k, harmonic, y0, y1); });
}

void sort_corners(std::vector<Corner>& corners) {
  std::sort(corners.begin(), corners.end(), [](const Corner& a, const Corner& b) {
    if (a.score != b.score) return a.score > b.score;
    if (a.y != b.y) return a.y < b.y;
    return a.x < b.x;
  });
}

std::vector<Corner> harris_nms(const cv::Mat& response, float threshold) {
  std::vector<Corner> corners;
  const int w = response.cols, h = response.rows;
  for (int y = 0; y < h; ++y) {
    const float* row = response.ptr<float>(y);
    if (y == 0 || y == h - 1 || w < 3) {
      for (int x = 0; x < w; ++x)
        if (row[x] > threshold && is_max(response, x, y, threshold))
          corners.push_back({float(x), float(y), row[x]});
      continue;
    }
    const float* up = response.ptr<float>(y - 1);
    const float* dn = response.ptr<float>(y + 1);
    for (int x = 0; x < w; ++x) {
      if (!(row[x] > threshold)) continue;
      const bool inside = x > 0 && x < w - 1;
      if (inside ? is_max_inside(up, row, dn, x) : is_max(response, x, y, threshold))
        corners.push_back({float(x), float(y), row[x]});
    }
  }
  sort_corners(corners);
  return corners;
}

}  // namespace uav::fallback
