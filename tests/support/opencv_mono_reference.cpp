// opencv_sift_triangulate: detect, match with the ratio test, triangulate.
#include "support/opencv_mono_reference.hpp"

#include <opencv2/calib3d.hpp>
#include <vector>

namespace uav::testkit {

cv::Mat projection_matrix(const PinholeCamera& cam, const Eigen::Isometry3d& cam_to_world) {
  const Eigen::Matrix<double, 3, 4> P = cam_to_world.inverse().matrix().topRows<3>();
  cv::Mat m(3, 4, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m.at<double>(r, c) = P(r, c);
  return cv::Mat(cam.K) * m;
}

cv::Mat opencv_sift_triangulate(cv::SIFT& sift, const cv::Mat& prev, const cv::Mat& cur,
                                const cv::Mat& P_prev, const cv::Mat& P_cur) {
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db;
  sift.detectAndCompute(prev, cv::noArray(), ka, da);
  sift.detectAndCompute(cur, cv::noArray(), kb, db);
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_L2).knnMatch(da, db, knn, 2);
  std::vector<cv::Point2f> pa, pb;
  for (auto& m : knn)
    if (m.size() == 2 && m[0].distance < 0.6f * m[1].distance) {
      pa.push_back(ka[m[0].queryIdx].pt);
      pb.push_back(kb[m[0].trainIdx].pt);
    }
  cv::Mat X;
  if (!pa.empty()) cv::triangulatePoints(P_prev, P_cur, pa, pb, X);
  return X;
}

}  // namespace uav::testkit
