// make_rectification: the rectified form's Q, maps and point maps consistent with OpenCV's
// stereoRectify, and real EuRoC frames whose rows align after rectification (|dy| < 0.5 px).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "support/cli_runner.hpp"
#include "support/io_fixtures.hpp"
#include "support/kalibr_camchain.hpp"
#include "support/row_alignment.hpp"
#include "support/test_support.hpp"
#include "uav/calibration.hpp"
#include "uav/error.hpp"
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

using testkit::row_alignment;
using testkit::RowAlignment;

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

namespace uav {
namespace {

using testkit::write_camchain;

// T_BS of an EuRoC sensor.yaml, read here with cv::FileStorage (not the library's reader).
cv::Matx44d sensor_T_BS(const std::string& path) {
  cv::FileStorage fs(path, cv::FileStorage::READ);
  std::vector<double> d;
  fs["T_BS"]["data"] >> d;
  EXPECT_EQ(d.size(), 16u) << path;
  cv::Matx44d T;
  for (int i = 0; i < 16 && i < int(d.size()); ++i) T(i / 4, i % 4) = d[std::size_t(i)];
  return T;
}

double max_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  double m = 0;
  cv::minMaxLoc(cv::abs(a - b), nullptr, &m);
  return m;
}

// The EuRoC rig written as a Kalibr camchain (cam1's T_cn_cnm1 = T_BS1^-1 T_BS0) rectifies
// exactly as the two sensor.yaml files do.
TEST(RectificationEuroc, KalibrCamchainMatchesTheSensorYamlPair) {
  UAV_DATA_OR_SKIP(mav, "euroc_v1_01_easy/clip/mav0");
  const StereoCalibration asl =
      read_stereo_calibration(mav + "/cam0/sensor.yaml", mav + "/cam1/sensor.yaml");
  const cv::Matx44d T =
      sensor_T_BS(mav + "/cam1/sensor.yaml").inv() * sensor_T_BS(mav + "/cam0/sensor.yaml");
  const std::string path = testkit::scratch_dir("kalibr") + "/camchain.yaml";
  write_camchain(path, {asl.left, asl.right}, "radtan", T);
  const StereoCalibration kalibr = read_stereo_calibration(path);
  EXPECT_EQ(kalibr.left.image_size, asl.left.image_size);
  const RectifiedStereo a = make_rectification(asl), b = make_rectification(kalibr);
  EXPECT_LT(max_abs_diff(a.map_left_x, b.map_left_x), 0.1);
  EXPECT_LT(max_abs_diff(a.map_left_y, b.map_left_y), 0.1);
  EXPECT_LT(max_abs_diff(a.map_right_x, b.map_right_x), 0.1);
  EXPECT_LT(max_abs_diff(a.map_right_y, b.map_right_y), 0.1);
  EXPECT_NEAR(a.baseline, b.baseline, 1e-6);
  // cam0 alone is the mono camera.
  EXPECT_EQ(read_camera_intrinsics(path).K, asl.left.K);
  // Without the extrinsics the error names the field.
  write_camchain(path, {asl.left, asl.right}, "radtan", T, false);
  try {
    read_stereo_calibration(path);
    ADD_FAILURE() << "a camchain without cam1.T_cn_cnm1 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cam1.T_cn_cnm1"), std::string::npos) << e.what();
  }
}

// The rectified pixel whose source (map_x, map_y) is `p`: nearest map entry, then Newton steps
// on the bilinear map.
cv::Point2d invert_map(const cv::Mat& mx, const cv::Mat& my, cv::Point2d p) {
  double best = 1e30;
  cv::Point2d q;
  for (int y = 0; y < mx.rows; ++y)
    for (int x = 0; x < mx.cols; ++x) {
      const double d = std::hypot(mx.at<float>(y, x) - p.x, my.at<float>(y, x) - p.y);
      if (d < best) best = d, q = {double(x), double(y)};
    }
  auto at = [](const cv::Mat& m, cv::Point2d s) {
    cv::Mat v;
    cv::getRectSubPix(m, {1, 1}, cv::Point2f(float(s.x), float(s.y)), v);
    return double(v.at<float>(0, 0));
  };
  for (int it = 0; it < 10; ++it) {
    const double fx = at(mx, q) - p.x, fy = at(my, q) - p.y;
    const double a = at(mx, q + cv::Point2d(1, 0)) - at(mx, q),
                 b = at(mx, q + cv::Point2d(0, 1)) - at(mx, q);
    const double c = at(my, q + cv::Point2d(1, 0)) - at(my, q),
                 d = at(my, q + cv::Point2d(0, 1)) - at(my, q);
    const double det = a * d - b * c;
    if (std::abs(det) < 1e-12) break;
    q -= cv::Point2d((d * fx - b * fy) / det, (-c * fx + a * fy) / det);
  }
  return q;
}

// A fisheye (equidistant) rig with known coefficients: points projected into its two
// distorted views land on the same rectified row (within 0.5 px) at the disparity of their
// depth.
TEST(Rectification, EquidistantRigAlignsRowsAndKeepsDepth) {
  StereoCalibration c;
  c.left.K = cv::Matx33d(210, 0, 161, 0, 209, 119, 0, 0, 1);
  c.right.K = cv::Matx33d(212, 0, 158, 0, 211, 122, 0, 0, 1);
  c.left.D = (cv::Mat_<double>(1, 4) << 0.06, -0.012, 0.003, -0.0006);
  c.right.D = (cv::Mat_<double>(1, 4) << 0.05, -0.010, 0.002, -0.0004);
  c.left.model = c.right.model = LensModel::Equidistant;
  c.left.image_size = c.right.image_size = cv::Size(320, 240);
  cv::Mat R;
  cv::Rodrigues(cv::Vec3d(0.004, -0.01, 0.003), R);
  c.R = cv::Matx33d(R.ptr<double>());
  c.T = cv::Vec3d(-0.10, 0.001, -0.002);
  c.source = "fisheye rig";
  // Through the file formats: camchain with the equidistant model.
  const std::string path = testkit::scratch_dir("kalibr_equi") + "/camchain.yaml";
  cv::Matx44d T = cv::Matx44d::eye();
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 3; ++x) T(y, x) = c.R(y, x);
    T(y, 3) = c.T[y];
  }
  write_camchain(path, {c.left, c.right}, "equidistant", T);
  const StereoCalibration read = read_stereo_calibration(path);
  ASSERT_EQ(read.left.model, LensModel::Equidistant);
  const RectifiedStereo r = make_rectification(read);
  ASSERT_FALSE(r.identity());
  cv::RNG rng(7);
  int checked = 0;
  for (int i = 0; i < 40; ++i) {
    const double z = rng.uniform(1.0, 8.0);
    const cv::Point3d X(rng.uniform(-0.5, 0.5) * z, rng.uniform(-0.35, 0.35) * z, z);
    const cv::Matx31d Xr = c.R * cv::Matx31d(X.x, X.y, X.z) + cv::Matx31d(c.T[0], c.T[1], c.T[2]);
    std::vector<cv::Point3d> ol{X}, orr{cv::Point3d(Xr(0), Xr(1), Xr(2))};
    std::vector<cv::Point2d> pl, pr;
    cv::fisheye::projectPoints(ol, pl, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(c.left.K),
                               c.left.D);
    cv::fisheye::projectPoints(orr, pr, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(c.right.K),
                               c.right.D);
    const cv::Point2f ql = original_to_rectified_left(r, read, cv::Point2f(pl[0]));
    if (ql.x < 5 || ql.y < 5 || ql.x > 314 || ql.y > 234) continue;
    const cv::Point2d qr = invert_map(r.map_right_x, r.map_right_y, pr[0]);
    if (qr.x < 5 || qr.x > 314) continue;
    ++checked;
    EXPECT_LT(std::abs(ql.y - qr.y), 0.5) << "point " << X;
    // Depth along the rectified left camera's axis from the disparity.
    const cv::Matx31d Xrect = r.R1 * cv::Matx31d(X.x, X.y, X.z);
    EXPECT_NEAR(r.fx * r.baseline / (ql.x - qr.x), Xrect(2), 0.02 * Xrect(2)) << "point " << X;
    // The left pixel maps back to where the fisheye camera saw it.
    const cv::Point2f back = rectified_to_original_left(r, read, ql);
    EXPECT_LT(cv::norm(cv::Point2d(back) - pl[0]), 0.05);
  }
  EXPECT_GE(checked, 20);
}

}  // namespace
}  // namespace uav
