// make_rectification: the rectified form's Q, maps and point maps consistent with OpenCV's
// stereoRectify, and real EuRoC frames whose rows align after rectification (|dy| < 0.5 px).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "support/io_fixtures.hpp"
#include "support/test_support.hpp"
#include "uav/calibration.hpp"
#include "uav/image_io.hpp"

namespace uav {
namespace {

StereoCalibration synthetic_rig() {
  StereoCalibration c;
  c.left.K = cv::Matx33d(500, 0, 322, 0, 498, 236, 0, 0, 1);
  c.right.K = cv::Matx33d(505, 0, 317, 0, 503, 243, 0, 0, 1);
  c.left.D = (cv::Mat_<double>(1, 5) << -0.25, 0.07, 0.001, -0.0005, 0);
  c.right.D = (cv::Mat_<double>(1, 5) << -0.22, 0.05, -0.0008, 0.0004, 0);
  c.left.image_size = c.right.image_size = cv::Size(640, 480);
  cv::Mat R;
  cv::Rodrigues(cv::Vec3d(0.01, -0.02, 0.005), R);
  c.R = cv::Matx33d(R.ptr<double>());
  c.T = cv::Vec3d(-0.12, 0.002, -0.003);
  c.source = "synthetic";
  return c;
}

cv::Point2d undistort(cv::Point2d p, const CameraIntrinsics& k, const cv::Mat& R,
                      const cv::Mat& P) {
  std::vector<cv::Point2d> in{p}, out;
  cv::undistortPoints(
      in, out, cv::Mat(k.K), k.D, R, P,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  return out[0];
}

TEST(Rectification, RectifiedFormIsIdentityWithQ) {
  StereoCalibration c;
  c.left.K = c.right.K = cv::Matx33d(450, 0, 319.5, 0, 440, 239.5, 0, 0, 1);
  c.left.image_size = c.right.image_size = cv::Size(640, 480);
  c.T = cv::Vec3d(-0.12, 0, 0);
  c.rectified = true;
  const RectifiedStereo r = make_rectification(c);
  EXPECT_TRUE(r.identity());
  EXPECT_TRUE(r.map_left_x.empty() && r.map_right_y.empty());
  EXPECT_DOUBLE_EQ(r.baseline, 0.12);
  EXPECT_EQ(r.size, cv::Size(640, 480));
  const cv::Point2f p(100.25f, 50.5f);
  EXPECT_EQ(rectified_to_original_left(r, c, p), p);
  EXPECT_EQ(original_to_rectified_left(r, c, p), p);
  // Q: pixel (x, y) with disparity d -> Z = fx B / d, X = (x - cx) Z / fx, Y = (y - cy) Z / fy.
  const double x = 400, y = 100, d = 27;
  const cv::Vec4d h = r.Q * cv::Vec4d(x, y, d, 1);
  const double Z = 450 * 0.12 / d;
  EXPECT_NEAR(h[2] / h[3], Z, 1e-12);
  EXPECT_NEAR(h[0] / h[3], (x - 319.5) * Z / 450, 1e-12);
  EXPECT_NEAR(h[1] / h[3], (y - 239.5) * Z / 440, 1e-12);
}

TEST(Rectification, BouguetMapsAgreeWithStereoRectify) {
  const StereoCalibration c = synthetic_rig();
  const RectifiedStereo r = make_rectification(c);
  ASSERT_FALSE(r.identity());
  EXPECT_EQ(r.map_left_x.type(), CV_32FC1);
  EXPECT_EQ(r.map_left_x.size(), cv::Size(640, 480));
  EXPECT_NEAR(r.baseline, cv::norm(c.T), 1e-9);
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(cv::Mat(c.left.K), c.left.D, cv::Mat(c.right.K), c.right.D, r.size,
                    cv::Mat(c.R), cv::Mat(c.T), R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0,
                    r.size);
  // 3-D points seen by both cameras map to the same rectified row, with Q giving their depth.
  cv::RNG rng(7);
  for (int i = 0; i < 50; ++i) {
    const cv::Vec3d X(rng.uniform(-1.0, 1.0), rng.uniform(-0.8, 0.8), rng.uniform(1.5, 8.0));
    std::vector<cv::Point3d> obj{cv::Point3d(X[0], X[1], X[2])};
    std::vector<cv::Point2d> pl, pr;
    cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(c.left.K), c.left.D, pl);
    cv::Mat rvec;
    cv::Rodrigues(cv::Mat(c.R), rvec);
    cv::projectPoints(obj, rvec, cv::Mat(c.T), cv::Mat(c.right.K), c.right.D, pr);
    const cv::Point2f l = original_to_rectified_left(r, c, cv::Point2f(pl[0]));
    const cv::Point2d rr = undistort(pr[0], c.right, R2, P2);
    EXPECT_NEAR(l.y, rr.y, 1e-3);
    const cv::Vec4d h = r.Q * cv::Vec4d(l.x, l.y, l.x - rr.x, 1);
    const cv::Vec3d Xr = r.R1 * X;
    EXPECT_NEAR(h[2] / h[3], Xr[2], 1e-3 * Xr[2]);
    EXPECT_NEAR(h[0] / h[3], Xr[0], 2e-3);
    const cv::Point2f back = rectified_to_original_left(r, c, l);
    EXPECT_NEAR(back.x, pl[0].x, 1e-3);
    EXPECT_NEAR(back.y, pl[0].y, 1e-3);
  }
  // The maps send a rectified pixel to the source pixel that rectifies back onto it.
  for (int y = 40; y < 480; y += 97)
    for (int x = 30; x < 640; x += 113) {
      const cv::Point2d sl(r.map_left_x.at<float>(y, x), r.map_left_y.at<float>(y, x));
      const cv::Point2d ul = undistort(sl, c.left, R1, P1);
      EXPECT_NEAR(ul.x, x, 0.01);
      EXPECT_NEAR(ul.y, y, 0.01);
      const cv::Point2f viaapi = rectified_to_original_left(r, c, cv::Point2f(float(x), float(y)));
      EXPECT_NEAR(viaapi.x, sl.x, 0.01);
      EXPECT_NEAR(viaapi.y, sl.y, 0.01);
      const cv::Point2d sr(r.map_right_x.at<float>(y, x), r.map_right_y.at<float>(y, x));
      const cv::Point2d ur = undistort(sr, c.right, R2, P2);
      EXPECT_NEAR(ur.x, x, 0.01);
      EXPECT_NEAR(ur.y, y, 0.01);
    }
}

// Median |dy| of left-right matches: corners of the left image matched into a band of the
// right image by normalised cross-correlation, with a sub-pixel parabola fit in y.
struct RowAlignment {
  double median_abs_dy = 0;
  std::size_t matches = 0;
};

RowAlignment row_alignment(const cv::Mat& left, const cv::Mat& right) {
  constexpr int kHalf = 7, kMaxDisparity = 110, kDy = 12;
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(left, corners, 500, 0.01, 12);
  std::vector<double> dys;
  for (const cv::Point2f& c : corners) {
    const int x = int(std::lround(c.x)), y = int(std::lround(c.y));
    if (x - kHalf - kMaxDisparity < 0 || x + kHalf + 3 >= left.cols || y - kHalf - kDy < 0 ||
        y + kHalf + kDy >= left.rows)
      continue;
    const cv::Mat tmpl = left(cv::Rect(x - kHalf, y - kHalf, 2 * kHalf + 1, 2 * kHalf + 1));
    const cv::Rect band(x - kHalf - kMaxDisparity, y - kHalf - kDy,
                        2 * kHalf + 1 + kMaxDisparity + 3, 2 * kHalf + 1 + 2 * kDy);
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
    std::nth_element(dys.begin(), dys.begin() + dys.size() / 2, dys.end());
    r.median_abs_dy = dys[dys.size() / 2];
  }
  return r;
}

TEST(RectificationEuroc, FirstFrameRowsAlignWithinHalfPixel) {
  const std::string frame = "1403715273262142976.png";
  UAV_DATA_OR_SKIP(mav, "euroc_v1_01_easy/clip/mav0");
  const StereoCalibration c =
      read_stereo_calibration(mav + "/cam0/sensor.yaml", mav + "/cam1/sensor.yaml");
  const RectifiedStereo r = make_rectification(c);
  if (!std::filesystem::exists(mav + "/cam0/data/" + frame))
    UAV_DATA_SKIP("EuRoC clip frame " << frame << " absent");
  const cv::Mat left = read_image_gray(mav + "/cam0/data/" + frame);
  const cv::Mat right = read_image_gray(mav + "/cam1/data/" + frame);
  ASSERT_EQ(left.size(), r.size);
  cv::Mat left_rect, right_rect;
  cv::remap(left, left_rect, r.map_left_x, r.map_left_y, cv::INTER_LINEAR);
  cv::remap(right, right_rect, r.map_right_x, r.map_right_y, cv::INTER_LINEAR);
  const RowAlignment raw = row_alignment(left, right);
  const RowAlignment rect = row_alignment(left_rect, right_rect);
  std::cout << "[          ] EuRoC frame 0: median |dy| " << raw.median_abs_dy << " px raw ("
            << raw.matches << " matches), " << rect.median_abs_dy << " px rectified ("
            << rect.matches << " matches); fx " << r.fx << ", baseline " << r.baseline << " m\n";
  ASSERT_GE(rect.matches, 50u);
  EXPECT_LT(rect.median_abs_dy, 0.5);
  EXPECT_GT(raw.median_abs_dy, rect.median_abs_dy);
  EXPECT_NEAR(r.baseline, 0.110, 0.002);
}

}  // namespace
}  // namespace uav
