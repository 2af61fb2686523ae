// make_rectification (Bouguet, via cv::stereoRectify + cv::initUndistortRectifyMap) and the
// point maps between the original and the rectified left image.
#include <opencv2/calib3d.hpp>
#include <vector>

#include "uav/calibration.hpp"
#include "uav/error.hpp"

namespace uav {

namespace {

// Q for a rectified pair with focal lengths fx, fy: Z = fx B / d, X = (x - cx) Z / fx,
// Y = (y - cy) Z / fy.
cv::Matx44d reprojection_matrix(double fx, double fy, double cx, double cy, double baseline) {
  const double s = fx / fy;
  return cv::Matx44d(1, 0, 0, -cx, 0, s, 0, -cy * s, 0, 0, 0, fx, 0, 0, 1.0 / baseline, 0);
}

// The four k1..k4 of an equidistant camera (none given: zeros), as cv::fisheye wants them.
cv::Mat fisheye_coefficients(const CameraIntrinsics& c, const std::string& source) {
  if (c.D.empty()) return cv::Mat::zeros(1, 4, CV_64F);
  if (c.D.total() != 4)
    throw Error(ErrorCode::InvalidArgument,
                source +
                    ": an equidistant camera has 4 distortion coefficients (k1 k2 k3 k4), got " +
                    std::to_string(c.D.total()));
  return c.D.reshape(1, 1);
}

}  // namespace

RectifiedStereo make_rectification(const StereoCalibration& c) {
  RectifiedStereo r;
  r.size = c.left.image_size;
  if (c.rectified) {
    const double baseline = cv::norm(c.T);
    if (!(baseline > 0))
      throw Error(ErrorCode::InvalidArgument,
                  c.source + ": make_rectification: baseline must be > 0 metres");
    r.fx = c.left.K(0, 0);
    r.fy = c.left.K(1, 1);
    r.cx = c.left.K(0, 2);
    r.cy = c.left.K(1, 2);
    r.baseline = baseline;
    r.Q = reprojection_matrix(r.fx, r.fy, r.cx, r.cy, baseline);
    r.P1 = cv::Matx34d(r.fx, 0, r.cx, 0, 0, r.fy, r.cy, 0, 0, 0, 1, 0);
    return r;
  }
  if (r.size.width <= 0 || r.size.height <= 0)
    throw Error(ErrorCode::InvalidArgument,
                c.source +
                    ": make_rectification: image size unknown (no image_width / "
                    "image_height): set left.image_size from the images");
  if (!c.right.image_size.empty() && c.right.image_size != r.size)
    throw Error(ErrorCode::InvalidArgument,
                c.source + ": make_rectification: left and right image sizes differ");
  if (c.left.model != c.right.model)
    throw Error(ErrorCode::InvalidArgument,
                c.source + ": make_rectification: the two cameras have different lens models");
  cv::Mat R1, R2, P1, P2, Q;
  if (c.left.model == LensModel::Equidistant) {
    const cv::Mat D1 = fisheye_coefficients(c.left, c.source),
                  D2 = fisheye_coefficients(c.right, c.source);
    cv::fisheye::stereoRectify(cv::Mat(c.left.K), D1, cv::Mat(c.right.K), D2, r.size, cv::Mat(c.R),
                               cv::Mat(c.T), R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, r.size,
                               0.0, 1.0);
    cv::fisheye::initUndistortRectifyMap(cv::Mat(c.left.K), D1, R1, P1, r.size, CV_32FC1,
                                         r.map_left_x, r.map_left_y);
    cv::fisheye::initUndistortRectifyMap(cv::Mat(c.right.K), D2, R2, P2, r.size, CV_32FC1,
                                         r.map_right_x, r.map_right_y);
  } else {
    cv::stereoRectify(cv::Mat(c.left.K), c.left.D, cv::Mat(c.right.K), c.right.D, r.size,
                      cv::Mat(c.R), cv::Mat(c.T), R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0,
                      r.size);
    cv::initUndistortRectifyMap(cv::Mat(c.left.K), c.left.D, R1, P1, r.size, CV_32FC1, r.map_left_x,
                                r.map_left_y);
    cv::initUndistortRectifyMap(cv::Mat(c.right.K), c.right.D, R2, P2, r.size, CV_32FC1,
                                r.map_right_x, r.map_right_y);
  }
  R1.convertTo(R1, CV_64F);
  P1.convertTo(P1, CV_64F);
  P2.convertTo(P2, CV_64F);
  r.R1 = cv::Matx33d(R1.ptr<double>());
  r.P1 = cv::Matx34d(P1.ptr<double>());
  r.fx = r.P1(0, 0);
  r.fy = r.P1(1, 1);
  r.cx = r.P1(0, 2);
  r.cy = r.P1(1, 2);
  r.baseline = -P2.at<double>(0, 3) / P2.at<double>(0, 0);
  if (!(r.baseline > 0))
    throw Error(ErrorCode::InvalidArgument,
                c.source +
                    ": make_rectification: rectified baseline is not positive (the right "
                    "camera is not to the right of the left one)");
  r.Q = reprojection_matrix(r.fx, r.fy, r.cx, r.cy, r.baseline);
  return r;
}

cv::Point2f rectified_to_original_left(const RectifiedStereo& r, const StereoCalibration& c,
                                       cv::Point2f p) {
  if (c.rectified || r.identity()) return p;
  const cv::Vec3d ray((p.x - r.cx) / r.fx, (p.y - r.cy) / r.fy, 1.0);
  const cv::Vec3d orig = r.R1.t() * ray;
  std::vector<cv::Point3d> obj{cv::Point3d(orig[0], orig[1], orig[2])};
  std::vector<cv::Point2d> img;
  if (c.left.model == LensModel::Equidistant)
    cv::fisheye::projectPoints(obj, img, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(c.left.K),
                               fisheye_coefficients(c.left, c.source));
  else
    cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(c.left.K), c.left.D,
                      img);
  return cv::Point2f(float(img[0].x), float(img[0].y));
}

cv::Point2f original_to_rectified_left(const RectifiedStereo& r, const StereoCalibration& c,
                                       cv::Point2f p) {
  if (c.rectified || r.identity()) return p;
  std::vector<cv::Point2d> src{cv::Point2d(p.x, p.y)}, dst;
  if (c.left.model == LensModel::Equidistant) {
    cv::fisheye::undistortPoints(src, dst, cv::Mat(c.left.K),
                                 fisheye_coefficients(c.left, c.source), cv::Mat(r.R1),
                                 cv::Mat(r.P1));
    return cv::Point2f(float(dst[0].x), float(dst[0].y));
  }
  cv::undistortPoints(
      src, dst, cv::Mat(c.left.K), c.left.D, cv::Mat(r.R1), cv::Mat(r.P1),
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  return cv::Point2f(float(dst[0].x), float(dst[0].y));
}

}  // namespace uav
