// sift_descriptor: rotated window, trilinear voting, normalise / clip / renormalise.
#include "features/sift_descriptor.hpp"
#include "fallback/simd_clones.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace uav::features {

namespace {

constexpr int kCells = 4;        // d: cells per side
constexpr int kBins = 8;         // n: orientation bins per cell
constexpr float kCellWidth = 3;  // cell side, in keypoint sigmas
constexpr float kClip = 0.2f;    // clip of the normalised vector
constexpr float kScale = 512;    // final scale (OpenCV's)
constexpr int kMaxRadius = 96;   // cap on the window radius, pixels
constexpr int kMaxRow = 2 * kMaxRadius + 1;
// row_bins runs over a multiple of kRowBlock columns (real image columns beside the window's
// where there are), so that its vectorised loop needs no one-by-one tail; scatter takes only
// the window's own.
constexpr int kRowBlock = 8;
constexpr int kMaxBlocked = (kMaxRow + kRowBlock - 1) / kRowBlock * kRowBlock;
constexpr int kPrefetchRows = 4;  // rows ahead whose gradients are prefetched
constexpr float kTwoPi = 6.28318530717959f;

// Padded histogram: cells at rows and cols -1..d, one vector of the n orientation bins each.
constexpr int kPr = kCells + 2;
typedef float VecF __attribute__((vector_size(kBins * sizeof(float))));

// dx range (lo, hi) where a * dx + b lies in (-1, d), intersected into [lo, hi].
void clip_interval(float a, float b, float& lo, float& hi) {
  if (a == 0) {
    if (!(b > -1 && b < kCells)) hi = lo - 1;
    return;
  }
  const float e0 = (-1 - b) / a, e1 = (kCells - b) / a;
  lo = std::max(lo, std::min(e0, e1));
  hi = std::min(hi, std::max(e0, e1));
}

// One row of samples, first pass (vectorised: selects only; this file is compiled with
// -fno-math-errno -fno-trapping-math): for samples i0..i1 (wx[i - i0]: column i's Gaussian
// weight) the base cell, the two orientation bins with their weights, and the bilinear
// weights of the 2 x 2 cells; samples outside the d x d cells get weight 0 (and in-range
// cells).
struct RowBins {
  int cell[kMaxBlocked];
  int o0[kMaxBlocked], o1[kMaxBlocked];    // n * the orientation bins o0 and (o0 + 1) mod n
  float f0[kMaxBlocked], f1[kMaxBlocked];  // their weights, 1 - fo and fo
  float w[4][kMaxBlocked];                 // cells (0, 0), (0, 1), (1, 0), (1, 1) from the base
};

UAV_SIMD_CLONES void row_bins(const float* m, const float* o, const float* wx, int i0, int i1,
                              float x, float rb0, float cb0, float s, float c, float angle,
                              float wy, RowBins& out) {
  const float to_bin = kBins / kTwoPi;
  for (int i = i0; i <= i1; ++i) {
    const float dx = float(i) - x;
    const float rb = -s * dx + rb0, cb = c * dx + cb0;
    const bool inside = (rb > -1) & (rb < kCells) & (cb > -1) & (cb < kCells);
    float ob = (o[i] - angle) * to_bin;
    ob = ob < 0 ? ob + kBins : ob;
    ob = ob >= kBins ? ob - kBins : ob;
    const float rc = std::min(std::max(rb, -1.0f), kCells - 0.001f);
    const float cc = std::min(std::max(cb, -1.0f), kCells - 0.001f);
    const int r0 = int(rc + 1) - 1, c0 = int(cc + 1) - 1;
    const int o0 = std::min(int(ob), kBins - 1);
    const int k = i - i0;
    out.cell[k] = (r0 + 1) * kPr + (c0 + 1);
    out.o0[k] = o0 * kBins;  // offsets of their rows in kUnit
    out.o1[k] = ((o0 + 1) & (kBins - 1)) * kBins;
    const float fr = rc - float(r0), fc = cc - float(c0), fo = ob - float(o0);
    out.f0[k] = 1 - fo;
    out.f1[k] = fo;
    const float mv = m[i] * wx[i - i0] * wy;
    const float v = inside ? mv : 0.0f;
    const float v1 = v * fr, v0 = v - v1;
    const float v11 = v1 * fc, v01 = v0 * fc;
    out.w[0][k] = v0 - v01;
    out.w[1][k] = v01;
    out.w[2][k] = v1 - v11;
    out.w[3][k] = v11;
  }
}

// Rows of the 8 x 8 identity: unit orientation vectors.
alignas(32) constexpr float kUnit[kBins][kBins] = {
    {1, 0, 0, 0, 0, 0, 0, 0}, {0, 1, 0, 0, 0, 0, 0, 0}, {0, 0, 1, 0, 0, 0, 0, 0},
    {0, 0, 0, 1, 0, 0, 0, 0}, {0, 0, 0, 0, 1, 0, 0, 0}, {0, 0, 0, 0, 0, 1, 0, 0},
    {0, 0, 0, 0, 0, 0, 1, 0}, {0, 0, 0, 0, 0, 0, 0, 1}};

// Sample k's orientation vector: f0 in lane o0, f1 in lane o1, zeros elsewhere (f0 e_o0 +
// f1 e_o1 is exact).
inline void orientation_vector(const RowBins& b, int k, VecF& ov) {
  VecF e0, e1;
  std::memcpy(&e0, &kUnit[0][0] + b.o0[k], sizeof e0);
  std::memcpy(&e1, &kUnit[0][0] + b.o1[k], sizeof e1);
  ov = b.f0[k] * e0 + b.f1[k] * e1;
}

// Second pass: adds the orientation vector of each sample k in [k0, k1) times its 2 x 2 cells'
// weights to the histogram. Consecutive samples of a row mostly share their base cell: a run of
// them is summed in registers and added to the histogram once.
UAV_SIMD_CLONES void scatter(const RowBins& b, int k0, int n, VecF* hist) {
  for (int k = k0; k < n;) {
    const int cell = b.cell[k];
    VecF s0{}, s1{}, s2{}, s3{}, ov;
    for (; k < n && b.cell[k] == cell; ++k) {
      orientation_vector(b, k, ov);
      s0 += b.w[0][k] * ov;
      s1 += b.w[1][k] * ov;
      s2 += b.w[2][k] * ov;
      s3 += b.w[3][k] * ov;
    }
    VecF* h = hist + cell;
    h[0] += s0;
    h[1] += s1;
    h[kPr] += s2;
    h[kPr + 1] += s3;
  }
}

void normalise(const VecF* hist, float* out) {
  float norm2 = 0;
  for (int r = 0; r < kCells; ++r)
    for (int cc = 0; cc < kCells; ++cc) {
      const VecF& h = hist[(r + 1) * kPr + (cc + 1)];
      float* d = out + (r * kCells + cc) * kBins;
      for (int b = 0; b < kBins; ++b) d[b] = h[b];
      for (int b = 0; b < kBins; ++b) norm2 += d[b] * d[b];
    }
  constexpr int n = kCells * kCells * kBins;
  const float clip = kClip * std::sqrt(norm2);
  float clipped2 = 0;
  for (int i = 0; i < n; ++i) {
    out[i] = std::min(out[i], clip);
    clipped2 += out[i] * out[i];
  }
  const float scale = clipped2 > 0 ? kScale / std::sqrt(clipped2) : 0.0f;
  for (int i = 0; i < n; ++i) out[i] *= scale;
}

}  // namespace

void sift_descriptor(const cv::Mat& mag, const cv::Mat& ori, float x, float y, float sigma,
                     float angle, float* out) {
  const float cell = kCellWidth * sigma;
  const int radius =
      std::min(kMaxRadius, int(std::lround(cell * std::sqrt(2.0f) * (kCells + 1) * 0.5f)));
  const int xi = int(std::lround(x)), yi = int(std::lround(y));
  const int x0 = std::max(xi - radius, 0), x1 = std::min(xi + radius, mag.cols - 1);
  const int y0 = std::max(yi - radius, 0), y1 = std::min(yi + radius, mag.rows - 1);
  VecF hist[kPr * kPr] = {};
  // Rotation by -angle into the keypoint's frame, in cell units.
  const float c = std::cos(angle) / cell, s = std::sin(angle) / cell;
  // Gaussian weight of sigma d / 2 cells: rotation-invariant, hence separable in (dx, dy).
  const float sw = 0.5f * kCells * cell, k = -1.0f / (2 * sw * sw);
  // wx[i - xa] for columns i in xa..xb: the window's and up to kRowBlock - 1 beside it.
  const int xa = std::max(x0 - (kRowBlock - 1), 0), xb = std::min(x1 + kRowBlock - 1, mag.cols - 1);
  float wx[kMaxRow + 2 * (kRowBlock - 1)];
  for (int i = xa; i <= xb; ++i) wx[i - xa] = std::exp(k * (i - x) * (i - x));
  const float half = 0.5f * kCells - 0.5f;
  RowBins bins;
  for (int j = y0; j <= y1; ++j) {
    // The window's rows are far apart in memory: ask for a later row's cache lines early.
    if (j + kPrefetchRows <= y1) {
      const float* pm = mag.ptr<float>(j + kPrefetchRows);
      const float* po = ori.ptr<float>(j + kPrefetchRows);
      for (int i = x0; i <= x1; i += 16) {
        __builtin_prefetch(pm + i);
        __builtin_prefetch(po + i);
      }
    }
    const float dy = float(j) - y;
    const float rb0 = c * dy + half, cb0 = s * dy + half;
    // Columns whose sample can fall inside the cells (one spare on each side; the exact
    // test is in row_bins).
    float lo = -float(radius) - 1, hi = float(radius) + 1;
    clip_interval(-s, rb0, lo, hi);
    clip_interval(c, cb0, lo, hi);
    if (lo > hi) continue;
    const int i0 = std::max(x0, int(std::floor(x + lo)) - 1);
    const int i1 = std::min(x1, int(std::ceil(x + hi)) + 1);
    if (i0 > i1) continue;
    // Columns a0..a0 + len - 1 for row_bins: a multiple of kRowBlock within xa..xb that holds
    // i0..i1 (the extra columns' bins are computed and left unused).
    const int n = i1 - i0 + 1, blocked = (n + kRowBlock - 1) / kRowBlock * kRowBlock;
    const int len = blocked <= xb - xa + 1 ? blocked : n;
    const int a0 = std::max(xa, std::min(i0, xb - len + 1));
    row_bins(mag.ptr<float>(j), ori.ptr<float>(j), wx + (a0 - xa), a0, a0 + len - 1, x, rb0, cb0, s,
             c, angle, std::exp(k * dy * dy), bins);
    scatter(bins, i0 - a0, i0 - a0 + n, hist);
  }
  normalise(hist, out);
}

}  // namespace uav::features
