#include "edge_mix.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace uav::bench {

namespace {

bool discontinuous(float a, float b) {
  if ((a > 0) != (b > 0)) return true;
  if (a <= 0) return false;
  const float lo = std::min(a, b), hi = std::max(a, b);
  return hi - lo >= 1.0f && hi > 1.04f * lo;
}

}  // namespace

cv::Mat discontinuity_band(const cv::Mat& true_disparity, int k) {
  cv::Mat edge(true_disparity.size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < true_disparity.rows; ++y) {
    const float* d = true_disparity.ptr<float>(y);
    const float* below = y + 1 < true_disparity.rows ? true_disparity.ptr<float>(y + 1) : nullptr;
    for (int x = 0; x < true_disparity.cols; ++x) {
      if (x + 1 < true_disparity.cols && discontinuous(d[x], d[x + 1]))
        edge.at<uchar>(y, x) = edge.at<uchar>(y, x + 1) = 255;
      if (below && discontinuous(d[x], below[x]))
        edge.at<uchar>(y, x) = edge.at<uchar>(y + 1, x) = 255;
    }
  }
  if (k > 0)
    cv::dilate(edge, edge,
               cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * k + 1, 2 * k + 1)));
  return edge;
}

cv::Mat mix_at_band(const cv::Mat& matched16, const cv::Mat& truth16, const cv::Mat& band,
                    bool invalid) {
  cv::Mat out = matched16.clone();
  if (invalid)
    out.setTo(cv::Scalar(-16), band);
  else
    truth16.copyTo(out, band);
  return out;
}

cv::Mat farther_at_band(const cv::Mat& matched16, const cv::Mat& band, int reach) {
  cv::Mat valid = matched16.clone();
  valid.setTo(cv::Scalar(32767), matched16 <= 0);
  cv::Mat farthest;
  cv::erode(valid, farthest, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * reach + 1, 1)));
  farthest.setTo(cv::Scalar(-16), farthest == 32767);
  cv::Mat out = matched16.clone();
  farthest.copyTo(out, band);
  return out;
}

}  // namespace uav::bench
