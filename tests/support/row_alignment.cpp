// row_alignment: NCC matches of left corners along the right image's rows.
#include "support/row_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace uav::testkit {

RowAlignment row_alignment(const cv::Mat& left, const cv::Mat& right, int max_disparity) {
  constexpr int kHalf = 7, kDy = 12;
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(left, corners, 500, 0.01, 12);
  std::vector<double> dys;
  for (const cv::Point2f& c : corners) {
    const int x = int(std::lround(c.x)), y = int(std::lround(c.y));
    if (x - kHalf - max_disparity < 0 || x + kHalf + 3 >= left.cols || y - kHalf - kDy < 0 ||
        y + kHalf + kDy >= left.rows)
      continue;
    const cv::Mat tmpl = left(cv::Rect(x - kHalf, y - kHalf, 2 * kHalf + 1, 2 * kHalf + 1));
    const cv::Rect band(x - kHalf - max_disparity, y - kHalf - kDy,
                        2 * kHalf + 1 + max_disparity + 3, 2 * kHalf + 1 + 2 * kDy);
    cv::Mat score;
    cv::matchTemplate(right(band), tmpl, score, cv::TM_CCOEFF_NORMED);
    double best = 0;
    cv::Point at;
    cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
    if (best < 0.9 || at.y == 0 || at.y == score.rows - 1) continue;
    // Unique: no other peak (3+ px away) nearly as good.
    cv::Mat others = score.clone();
    cv::circle(others, at, 3, cv::Scalar(-1), cv::FILLED);
    double second = 0;
    cv::minMaxLoc(others, nullptr, &second);
    if (second > 0.97 * best) continue;
    const float a = score.at<float>(at.y - 1, at.x), b = score.at<float>(at.y, at.x),
                cc = score.at<float>(at.y + 1, at.x);
    const double denom = a - 2 * b + cc;
    const double sub = denom < 0 ? 0.5 * (a - cc) / denom : 0.0;
    dys.push_back(std::fabs(at.y + sub - kDy));
  }
  RowAlignment r;
  r.matches = dys.size();
  if (!dys.empty()) {
    std::nth_element(dys.begin(), dys.begin() + std::ptrdiff_t(dys.size() / 2), dys.end());
    r.median_abs_dy = dys[dys.size() / 2];
  }
  return r;
}

}  // namespace uav::testkit
