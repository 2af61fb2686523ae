// uav_eval_mono_kitti: the monocular pipeline and the OpenCV-only SIFT pipeline on KITTI
// odometry sequence 00, frame 0 paired with each of frames 1-5 and the ground-truth poses
// (UAV_DATA_DIR/kitti_seq00, see its SOURCE.txt), each point's depth in frame 0 against the
// stereo depth of frame 0 (StereoObstacleDetector, SGM, the KITTI rig). The poses' scale does
// not fit these images exactly (SOURCE.txt), so both pipelines are scored around their own
// median ratio mono z / stereo z: |ratio / median - 1| (median, share within 10 %).
// Usage: uav_eval_mono_kitti [DATA_DIR]
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <opencv2/features2d.hpp>
#include <string>
#include <vector>

#include "mono_scenes.hpp"
#include "support/opencv_mono_reference.hpp"
#include "support/test_support.hpp"
#include "uav/image_io.hpp"
#include "uav/mono_detector.hpp"
#include "uav/stereo_detector.hpp"

namespace {

using namespace uav;

constexpr double kFx = 718.856, kCx = 607.1928, kCy = 185.2157, kBaseline = 386.1448 / 718.856;

StereoCalibration kitti_rig(cv::Size size) {
  StereoCalibration c;
  c.left.K = cv::Matx33d(kFx, 0, kCx, 0, kFx, kCy, 0, 0, 1);
  c.left.image_size = size;
  c.right = c.left;
  c.T = cv::Vec3d(-kBaseline, 0, 0);
  c.rectified = true;
  return c;
}

// Rows of poses_frames0-5.txt: camera i to the frame-0 camera.
std::vector<Eigen::Isometry3d> read_poses(const std::string& path) {
  std::ifstream in(path);
  std::vector<Eigen::Isometry3d> out;
  for (;;) {
    Eigen::Matrix<double, 3, 4> m;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) in >> m(r, c);
    if (!in) break;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.matrix().topRows<3>() = m;
    out.push_back(T);
  }
  return out;
}

struct Score {
  std::vector<double> ratio;  ///< mono z / stereo z at the point's frame-0 pixel
  void add(const Eigen::Vector3d& p0, const cv::Mat& depth) {
    if (p0.z() < 1) return;
    const int u = int(std::lround(kFx * p0.x() / p0.z() + kCx));
    const int v = int(std::lround(kFx * p0.y() / p0.z() + kCy));
    if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) return;
    const float d = depth.at<float>(v, u);
    if (d > 0) ratio.push_back(p0.z() / d);
  }
  // Points, median ratio, median |ratio / median - 1|, share within 10 % of the median.
  void print(const char* who, int k) const {
    if (ratio.empty()) {
      std::printf("| 0-%d | %s | 0 | - | - | - |\n", k, who);
      return;
    }
    std::vector<double> r = ratio;
    std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
    const double med = r[r.size() / 2];
    std::vector<double> e;
    for (double x : ratio) e.push_back(std::abs(x / med - 1));
    std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
    const double within =
        double(std::count_if(e.begin(), e.end(), [](double x) { return x <= 0.1; })) / e.size();
    std::printf("| 0-%d | %s | %zu | %.3f | %.1f %% | %.1f %% |\n", k, who, ratio.size(), med,
                100 * e[e.size() / 2], 100 * within);
  }
};

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = (argc > 1 ? std::string(argv[1]) : testing::data_dir()) + "/kitti_seq00";
  const std::vector<Eigen::Isometry3d> poses = read_poses(dir + "/groundtruth/poses_frames0-5.txt");
  if (poses.size() < 6) {
    std::fprintf(stderr,
                 "uav_eval_mono_kitti: %s/groundtruth/poses_frames0-5.txt: %zu poses, "
                 "need 6\n",
                 dir.c_str(), poses.size());
    return 2;
  }
  Runtime& rt = testing::fallback_runtime();
  const cv::Mat f0 = read_image_gray(dir + "/image_0/000000.png");
  StereoObstacleDetector stereo(rt, kitti_rig(f0.size()), {});
  const cv::Mat depth = stereo.detect(f0, read_image_gray(dir + "/image_1/000000.png")).depth;
  const PinholeCamera cam{cv::Matx33d(kFx, 0, kCx, 0, kFx, kCy, 0, 0, 1), cv::Mat()};
  MonoObstacleDetector mono(rt, cam);
  auto sift = cv::SIFT::create();
  std::printf(
      "| frames | pipeline | points with stereo depth | median mono / stereo | median "
      "deviation from it | within 10 %% of it |\n|---|---|---|---|---|---|\n");
  for (int k = 1; k <= 5; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/image_0/%06d.png", k);
    const cv::Mat fk = read_image_gray(dir + name);
    Score ours, ref;
    const MonoResult r = mono.detect(f0, fk, poses[0], poses[k]);
    for (const auto& p : r.points)
      ours.add(poses[k] * Eigen::Vector3d(p.point.x, p.point.y, p.point.z), depth);
    cv::Mat X =
        testing::opencv_sift_triangulate(*sift, f0, fk, testing::projection_matrix(cam, poses[0]),
                                         testing::projection_matrix(cam, poses[k]));
    X.convertTo(X, CV_64F);
    for (int i = 0; i < X.cols; ++i) {
      const double w = X.at<double>(3, i);
      if (std::abs(w) < 1e-12) continue;
      const Eigen::Vector3d p(X.at<double>(0, i) / w, X.at<double>(1, i) / w,
                              X.at<double>(2, i) / w);
      if ((poses[k].inverse() * p).z() > 0.1) ref.add(p, depth);
    }
    ours.print("ours", k);
    ref.print("OpenCV SIFT", k);
  }
  return 0;
}
