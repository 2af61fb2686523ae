// stereo::connected_components (runs + union-find) against cv::connectedComponentsWithStats:
// same labels, boxes and areas, also for the scaled (nearest-neighbour upsampled) variant.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "stereo/components.hpp"

namespace uav {
namespace {

cv::Mat random_mask(cv::RNG& rng, int kind, cv::Size size) {
  cv::Mat m(size, CV_8UC1, cv::Scalar(0));
  if (kind == 0) {
    cv::randu(m, 0, 2);
    m *= 255;
  } else if (kind == 1) {
    cv::Mat r(size, CV_8UC1);
    cv::randu(r, 0, 100);
    m = r < 10;
  } else {
    for (int i = 0; i < 12; ++i)
      cv::circle(m, {rng.uniform(0, size.width), rng.uniform(0, size.height)}, rng.uniform(1, 30),
                 255, kind == 2 ? cv::FILLED : 1);
  }
  return m;
}

void expect_same(const cv::Mat& mask, int n, const cv::Mat& labels,
                 const std::vector<stereo::Component>& comps, const std::string& what,
                 int connectivity = 8) {
  cv::Mat ref, stats, centroids;
  const int n_ref =
      cv::connectedComponentsWithStats(mask, ref, stats, centroids, connectivity, CV_32S);
  ASSERT_EQ(n, n_ref) << what;
  ASSERT_EQ(cv::countNonZero(labels != ref), 0) << what;
  for (int i = 1; i < n; ++i) {
    const cv::Rect box(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                       stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    ASSERT_EQ(comps[std::size_t(i)].box, box) << what << " component " << i;
    ASSERT_EQ(comps[std::size_t(i)].area, stats.at<int>(i, cv::CC_STAT_AREA))
        << what << " component " << i;
    ASSERT_EQ(comps[std::size_t(i)].centroid.x, centroids.at<double>(i, 0)) << what;
    ASSERT_EQ(comps[std::size_t(i)].centroid.y, centroids.at<double>(i, 1)) << what;
  }
}

// Masks of every kind and awkward sizes (every 40th large, every 7th an ROI with foreground
// around it), each labelled by `label` (8- or `connectivity`) and checked against OpenCV.
template <class Label>
void check_random_masks(unsigned seed, int count, int connectivity, Label label) {
  cv::RNG rng(seed);
  for (int t = 0; t < count; ++t) {
    const bool big = t % 40 == 0;
    const cv::Size size = big ? cv::Size(rng.uniform(300, 760), rng.uniform(200, 480))
                              : cv::Size(rng.uniform(1, 120), rng.uniform(1, 90));
    cv::Mat m = random_mask(rng, t % 4, size);
    if (t % 7 == 0) {
      cv::Mat outer(size.height + 4, size.width + 6, CV_8UC1, cv::Scalar(255));
      m.copyTo(outer(cv::Rect(3, 2, size.width, size.height)));
      m = outer(cv::Rect(3, 2, size.width, size.height));
    }
    cv::Mat labels;
    std::vector<stereo::Component> comps;
    const int n = label(m, labels, comps);
    expect_same(m, n, labels, comps, "mask " + std::to_string(t), connectivity);
  }
}

TEST(StereoComponents, SameAsOpenCV) {
  check_random_masks(7, 400, 8, stereo::connected_components);
}

TEST(StereoComponents, FourConnectedSameAsOpenCV) {
  check_random_masks(13, 200, 4, stereo::connected_components4);
}

TEST(StereoComponents, ScaledSameAsUpsampled) {
  cv::RNG rng(11);
  for (int t = 0; t < 150; ++t) {
    const cv::Size small(rng.uniform(1, 80), rng.uniform(1, 60));
    const cv::Mat m = random_mask(rng, t % 4, small);
    // Blocks of 1 or 2 pixels per cell, as a nearest-neighbour upsampling gives.
    std::vector<int> xs{0}, ys{0};
    for (int x = 0; x < small.width; ++x) xs.push_back(xs.back() + rng.uniform(1, 3));
    for (int y = 0; y < small.height; ++y) ys.push_back(ys.back() + rng.uniform(1, 3));
    cv::Mat up(ys.back(), xs.back(), CV_8UC1);
    for (int y = 0; y < small.height; ++y)
      for (int x = 0; x < small.width; ++x)
        up(cv::Range(ys[std::size_t(y)], ys[std::size_t(y) + 1]),
           cv::Range(xs[std::size_t(x)], xs[std::size_t(x) + 1]))
            .setTo(m.at<uchar>(y, x));
    cv::Mat labels;
    std::vector<stereo::Component> comps;
    const int n = stereo::connected_components_scaled(m, xs, ys, labels, comps);
    cv::Mat up_labels(up.size(), CV_32SC1);
    for (int y = 0; y < up.rows; ++y)
      for (int x = 0; x < up.cols; ++x) {
        const int cy = int(std::upper_bound(ys.begin(), ys.end(), y) - ys.begin()) - 1;
        const int cx = int(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin()) - 1;
        up_labels.at<int>(y, x) = labels.at<int>(cy, cx);
      }
    expect_same(up, n, up_labels, comps, "scaled mask " + std::to_string(t));
  }
}

}  // namespace
}  // namespace uav
