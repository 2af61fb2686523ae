// Merge-gap diagnosis of the rendered-scene evaluation: the detection's own pixels (its
// contour, inside the cleaned band mask) that truly lie beyond the band, read against the
// rendered disparity.
#include "merge_gaps.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace uav::bench {

MergeGap merge_gap(const synth::SynthView& view, const cv::Mat& true_disparity,
                   const StereoResult& r, std::size_t band, std::size_t detection,
                   const std::vector<testkit::BandTruth>& truths, const std::vector<int>& merged) {
  const BandResult& b = r.bands[band];
  const StereoObstacle& det = b.obstacles[detection];
  cv::Mat own(view.labels.size(), CV_8UC1, cv::Scalar(0));
  cv::drawContours(own, std::vector<std::vector<cv::Point>>{det.contour}, 0, cv::Scalar(255),
                   cv::FILLED);
  if (!b.mask.empty()) own &= b.mask;
  cv::Mat merged_px(view.labels.size(), CV_8UC1, cv::Scalar(255));  // 0 on merged obstacles
  for (int y = 0; y < view.labels.rows; ++y)
    for (int x = 0; x < view.labels.cols; ++x)
      for (int k : merged)
        if (view.labels.at<int>(y, x) == truths[std::size_t(k)].id) merged_px.at<uchar>(y, x) = 0;
  cv::Mat dist;
  cv::distanceTransform(merged_px, dist, cv::DIST_L2, 3);
  cv::Mat gx, gy, texture;
  cv::Sobel(view.image, gx, CV_32F, 1, 0, 1);
  cv::Sobel(view.image, gy, CV_32F, 0, 1, 1);
  cv::blur(cv::abs(gx) + cv::abs(gy), texture, cv::Size(5, 5));
  MergeGap g;
  std::vector<float> errors;
  for (int y = 0; y < own.rows; ++y) {
    int run = 0;
    for (int x = 0; x < own.cols; ++x) {
      const float z = view.depth.at<float>(y, x);
      const bool gap = own.at<uchar>(y, x) && !(z > 0 && z < b.max_distance_m);
      run = gap ? run + 1 : 0;
      g.width_px = std::max(g.width_px, run);
      if (!gap) continue;
      ++g.pixels;
      const short d16 = r.disparity16.empty() ? short(-16) : r.disparity16.at<short>(y, x);
      const float truth = true_disparity.at<float>(y, x);
      if (d16 <= 0) {
        ++g.invalid;
      } else {
        const float e = d16 / 16.0f - std::max(truth, 0.0f);
        errors.push_back(e);
        g.filled += e > 1.0f;
      }
      g.near_edge += dist.at<float>(y, x) <= 3.0f;
      g.low_texture += texture.at<float>(y, x) < 6.0f;
    }
  }
  std::sort(errors.begin(), errors.end());
  const double median_error = errors.empty() ? 0.0 : errors[errors.size() / 2];
  char buf[256];
  const double n = std::max(1, g.pixels);
  std::snprintf(buf, sizeof buf,
                "gap %d px (widest run %d): empty %.0f %%, filled (> 1 px nearer) %.0f %%, "
                "median error %+.1f px, within 3 px of the merged %.0f %%, low-texture %.0f %%",
                g.pixels, g.width_px, 100 * g.invalid / n, 100 * g.filled / n, median_error,
                100 * g.near_edge / n, 100 * g.low_texture / n);
  g.text = buf;
  return g;
}

}  // namespace uav::bench
