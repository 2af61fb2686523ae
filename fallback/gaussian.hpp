// CPU twin of kernels/gaussian.cl: the rows and cols stages and the whole separable blur.
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "uav/border.hpp"

namespace uav::fallback {

/// Index of coordinate p along an axis of n pixels under border rule b.
int border_index(int p, int n, Border b);

/// `pad` (width + 2r floats) = src[border_index(x, width, b)] for x = -r .. width + r - 1.
void pad_row(const float* src, int width, int r, Border b, float* pad);

/// Rows stage of one row (see uav/gaussian.hpp), from its padded copy `pad`:
/// out[x] = wt[0] * pad[r+x] + sum_{i=1..r} wt[i] * (pad[r+x-i] + pad[r+x+i]).
/// wt[0..r] is the centre-out half kernel.
void gaussian_blur_rows(const float* pad, int width, const float* wt, int r, float* out);

/// Cols stage of one output row from the 2r + 1 rows-stage rows around it (rows[r] is the
/// centre row, rows[r -+ i] the rows at y -+ i after the border rule):
/// out[x] = wt[0] * rows[r][x] + sum_{i=1..r} wt[i] * (rows[r-i][x] + rows[r+i][x]).
void gaussian_blur_cols(const float* const* rows, int width, const float* wt, int r, float* out);

/// dst = Gaussian blur of the CV_32FC1 `src` with the centre-out half kernel `half`; dst is
/// allocated by the caller to src's size and type. Same arithmetic as uav::gaussian_blur.
/// With `prev` and `dog` (same size and type) it also writes dog = dst - prev, row by row as
/// each dst row is done (the SIFT cols + DoG stage, kernels/pyramid.cl).
void gaussian_blur(const cv::Mat& src, cv::Mat& dst, const std::vector<float>& half, Border b,
                   const cv::Mat* prev = nullptr, cv::Mat* dog = nullptr);

/// dog[x] = g[x] - prev[x], one row.
void subtract_row(const float* g, const float* prev, int width, float* dog);

}  // namespace uav::fallback
