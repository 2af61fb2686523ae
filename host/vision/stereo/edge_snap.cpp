#include "stereo/edge_snap.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <opencv2/imgproc.hpp>

namespace uav::stereo {

namespace {

// Sum of |L - R(x - d)| over the strip through (x, y): a column (vertical) or a row; negative
// when a strip pixel's match leaves the right image.
float strip_cost(const cv::Mat& left, const cv::Mat& right, int x, int y, float d, bool vertical,
                 int h) {
  const int w = left.cols, rows = left.rows;
  float sum = 0;
  for (int i = -h; i <= h; ++i) {
    const int px = vertical ? x : std::clamp(x + i, 0, w - 1);
    const int py = vertical ? std::clamp(y + i, 0, rows - 1) : y;
    const float xr = float(px) - d;
    if (xr < 0 || xr > float(w - 1)) return -1;
    const int x0 = int(xr);
    const int x1 = std::min(x0 + 1, w - 1);
    const float f = xr - float(x0);
    const uchar* r = right.ptr<uchar>(py);
    sum += std::fabs(float(left.ptr<uchar>(py)[px]) - ((1 - f) * float(r[x0]) + f * float(r[x1])));
  }
  return sum;
}

// The smallest valid value within `reach` along rows (horizontal) or columns.
cv::Mat farthest_within(const cv::Mat& d16, int reach, bool horizontal, short invalid) {
  cv::Mat valid = d16.clone();
  valid.setTo(cv::Scalar(SHRT_MAX), d16 <= invalid);
  const cv::Size k = horizontal ? cv::Size(2 * reach + 1, 1) : cv::Size(1, 2 * reach + 1);
  cv::Mat out;
  cv::erode(valid, out, cv::getStructuringElement(cv::MORPH_RECT, k), cv::Point(-1, -1), 1,
            cv::BORDER_CONSTANT, cv::Scalar(SHRT_MAX));
  return out;
}

}  // namespace

int snap_fattened_edges(cv::Mat& disparity16, const cv::Mat& left, const cv::Mat& right,
                        const EdgeSnapParams& p) {
  CV_Assert(disparity16.type() == CV_16SC1 && left.type() == CV_8UC1 && right.type() == CV_8UC1 &&
            left.size() == disparity16.size() && right.size() == left.size());
  if (p.jump_ratio <= 0) return 0;
  const cv::Mat far_row = farthest_within(disparity16, p.reach_x, true, p.invalid);
  const cv::Mat far_col = p.reach_y > 0
                              ? farthest_within(disparity16, p.reach_y, false, p.invalid)
                              : cv::Mat(disparity16.size(), CV_16SC1, cv::Scalar(SHRT_MAX));
  const cv::Mat in = disparity16.clone();
  const float floor_cost = float(p.min_cost_per_px) * float(2 * p.half_strip + 1);
  int changed = 0;
  for (int y = 0; y < in.rows; ++y) {
    const short* d = in.ptr<short>(y);
    const short* fr = far_row.ptr<short>(y);
    const short* fc = far_col.ptr<short>(y);
    short* out = disparity16.ptr<short>(y);
    for (int x = 0; x < in.cols; ++x) {
      if (d[x] <= p.invalid || d[x] <= 0) continue;
      auto wins = [&](short far, bool vertical) {
        if (far == SHRT_MAX || far <= 0 || d[x] - far < 16 || d[x] <= (1 + p.jump_ratio) * far)
          return false;
        const float own = strip_cost(left, right, x, y, float(d[x]) / 16, vertical, p.half_strip);
        if (own < floor_cost) return false;
        const float other = strip_cost(left, right, x, y, float(far) / 16, vertical, p.half_strip);
        return other >= 0 && other < float(p.better_ratio) * own;
      };
      if (wins(fr[x], true)) {
        out[x] = fr[x];
        ++changed;
      } else if (wins(fc[x], false)) {
        out[x] = fc[x];
        ++changed;
      }
    }
  }
  return changed;
}

}  // namespace uav::stereo
