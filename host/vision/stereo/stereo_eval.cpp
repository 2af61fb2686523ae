// score_disparity: Middlebury-style bad-pixel rates over pixels with ground truth.
#include "uav/stereo_eval.hpp"

#include <algorithm>
#include <cmath>

#include "ops/validate.hpp"

namespace uav {

DisparityScore score_disparity(const cv::Mat& disparity_px, const cv::Mat& gt_px, int left_border) {
  constexpr const char* op = "score_disparity";
  ops::require_image(op, "disparity_px", disparity_px, {CV_32FC1});
  ops::require_image(op, "gt_px", gt_px, {CV_32FC1});
  ops::require_same_size(op, "disparity_px", disparity_px, "gt_px", gt_px);
  long evaluated = 0, valid = 0, bad1 = 0, bad2 = 0;
  for (int y = 0; y < gt_px.rows; ++y) {
    const float* d = disparity_px.ptr<float>(y);
    const float* g = gt_px.ptr<float>(y);
    for (int x = std::max(0, left_border); x < gt_px.cols; ++x) {
      if (!(g[x] > 0)) continue;
      ++evaluated;
      if (!(d[x] > 0)) continue;  // also NaN
      ++valid;
      const double e = std::abs(double(d[x]) - double(g[x]));
      bad1 += e > 1.0;
      bad2 += e > 2.0;
    }
  }
  DisparityScore s;
  s.evaluated = evaluated;
  s.density = evaluated ? double(valid) / double(evaluated) : 0.0;
  s.bad1 = valid ? double(bad1) / double(valid) : 0.0;
  s.bad2 = valid ? double(bad2) / double(valid) : 0.0;
  return s;
}

}  // namespace uav
