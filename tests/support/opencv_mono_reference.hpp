// The OpenCV-only monocular reference (tests and benchmarks compare the mono pipeline with it).
#pragma once
#include <Eigen/Geometry>
#include <opencv2/features2d.hpp>

#include "uav/triangulation.hpp"

namespace uav::testkit {

/// 3x4 world -> pixel projection K [R | t] of a camera-to-world pose (cv::triangulatePoints).
cv::Mat projection_matrix(const PinholeCamera& cam, const Eigen::Isometry3d& cam_to_world);

/// cv::SIFT on both frames, cv::BFMatcher (L2) 2-NN with ratio 0.6, then cv::triangulatePoints
/// with the 3x4 projections of the two frames: the homogeneous points (4 x N, CV_32F or CV_64F
/// as OpenCV gives them), empty when no match passes the ratio test.
cv::Mat opencv_sift_triangulate(cv::SIFT& sift, const cv::Mat& prev, const cv::Mat& cur,
                                const cv::Mat& P_prev, const cv::Mat& P_cur);

}  // namespace uav::testkit
