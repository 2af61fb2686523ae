// evaluate_disparity_maps / evaluate_disparity_file: bad-1, bad-2, density, mean error.
#include <cmath>

#include "uav/disparity_file_eval.hpp"
#include "uav/error.hpp"
#include "uav/formats.hpp"

namespace uav {

DisparityFileScore evaluate_disparity_maps(const cv::Mat& disparity, const cv::Mat& gt,
                                           int left_border) {
  if (disparity.type() != CV_32FC1 || gt.type() != CV_32FC1)
    throw Error(ErrorCode::InvalidArgument,
                "evaluate_disparity_maps: disparity and gt must be CV_32FC1");
  if (disparity.size() != gt.size())
    throw Error(ErrorCode::InvalidArgument,
                "evaluate_disparity_maps: disparity is " + std::to_string(disparity.cols) + "x" +
                    std::to_string(disparity.rows) + " but gt is " + std::to_string(gt.cols) + "x" +
                    std::to_string(gt.rows));
  if (left_border < 0)
    throw Error(ErrorCode::InvalidArgument, "evaluate_disparity_maps: left_border must be >= 0");
  DisparityFileScore s;
  long long bad1 = 0, bad2 = 0;
  double err_sum = 0;
  for (int y = 0; y < gt.rows; ++y) {
    const float* g = gt.ptr<float>(y);
    const float* d = disparity.ptr<float>(y);
    for (int x = left_border; x < gt.cols; ++x) {
      if (!(std::isfinite(g[x]) && g[x] > 0)) continue;
      ++s.gt_pixels;
      if (!(std::isfinite(d[x]) && d[x] > 0)) continue;
      ++s.estimated_pixels;
      const double e = std::fabs(double(d[x]) - double(g[x]));
      err_sum += e;
      bad1 += e > 1.0;
      bad2 += e > 2.0;
    }
  }
  if (s.gt_pixels > 0) s.density = double(s.estimated_pixels) / double(s.gt_pixels);
  if (s.estimated_pixels > 0) {
    const double n = double(s.estimated_pixels);
    s.bad1 = double(bad1) / n;
    s.bad2 = double(bad2) / n;
    s.mean_abs_error = err_sum / n;
  }
  return s;
}

DisparityFileScore evaluate_disparity_file(const std::string& disparity_path,
                                           const std::string& gt_path, double gt_scale,
                                           int left_border) {
  const cv::Mat d = read_disparity_image(disparity_path);
  const cv::Mat g = read_disparity_image(gt_path, gt_scale);
  if (d.size() != g.size())
    throw Error(ErrorCode::InvalidArgument, disparity_path + " is " + std::to_string(d.cols) + "x" +
                                                std::to_string(d.rows) + " but " + gt_path +
                                                " is " + std::to_string(g.cols) + "x" +
                                                std::to_string(g.rows));
  return evaluate_disparity_maps(d, g, left_border);
}

}  // namespace uav
