// uav_eval_mono_real: the monocular pipeline and the OpenCV-only SIFT pipeline on real frames
// with ground-truth poses, each point's depth against the stereo depth of the same scene
// (StereoObstacleDetector, SGM): KITTI odometry sequence 00, frame 0 paired with each of frames
// 1-5 (UAV_DATA_DIR/kitti_seq00, see its SOURCE.txt), and the EuRoC V1_01 pairs with poses
// (img3 -> img2, 0.5 s apart, and the loop closure img1 -> img0; euroc_v1_01_easy/
// pairs_with_poses), compared in the rectified left frame of the stereo pair. The poses' scale
// need not fit the images (KITTI's does not, SOURCE.txt), so both pipelines are scored around
// their own median ratio mono z / stereo z: |ratio / median - 1| (median, share within 10 %).
// Usage: uav_eval_mono_real [DATA_DIR]
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <opencv2/features2d.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/opencv_mono_reference.hpp"
#include "support/test_support.hpp"
#include "uav/calibration.hpp"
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
  std::vector<double> ratio;  ///< mono z / stereo z at the point's pixel in the stereo view
  cv::Matx33d K{kFx, 0, kCx, 0, kFx, kCy, 0, 0, 1};  ///< the stereo view's (rectified) camera
  void add(const Eigen::Vector3d& p0, const cv::Mat& depth) {
    if (p0.z() < 0.3) return;
    const int u = int(std::lround(K(0, 0) * p0.x() / p0.z() + K(0, 2)));
    const int v = int(std::lround(K(1, 1) * p0.y() / p0.z() + K(1, 2)));
    if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) return;
    const float d = depth.at<float>(v, u);
    if (d > 0) ratio.push_back(p0.z() / d);
  }
  // Points, median ratio, median |ratio / median - 1|, share within 10 % of the median.
  void print(const char* who, const std::string& pair) const {
    if (ratio.empty()) {
      std::printf("| %s | %s | 0 | - | - | - |\n", pair.c_str(), who);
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
    std::printf("| %s | %s | %zu | %.3f | %.1f %% | %.1f %% |\n", pair.c_str(), who, ratio.size(),
                med, 100 * e[e.size() / 2], 100 * within);
  }
};

// The OpenCV pipeline's points (world frame) in front of both cameras.
std::vector<Eigen::Vector3d> opencv_points(cv::SIFT& sift, const PinholeCamera& cam,
                                           const cv::Mat& a, const cv::Mat& b,
                                           const Eigen::Isometry3d& pa,
                                           const Eigen::Isometry3d& pb) {
  cv::Mat X = testkit::opencv_sift_triangulate(sift, a, b, testkit::projection_matrix(cam, pa),
                                               testkit::projection_matrix(cam, pb));
  std::vector<Eigen::Vector3d> out;
  if (X.empty()) return out;
  X.convertTo(X, CV_64F);
  for (int i = 0; i < X.cols; ++i) {
    const double w = X.at<double>(3, i);
    if (std::abs(w) < 1e-12) continue;
    const Eigen::Vector3d p(X.at<double>(0, i) / w, X.at<double>(1, i) / w, X.at<double>(2, i) / w);
    if ((pa.inverse() * p).z() > 0.1 && (pb.inverse() * p).z() > 0.1) out.push_back(p);
  }
  return out;
}

// KITTI 00: frame 0 with frames 1-5, in frame 0's camera. False when the data is missing.
bool kitti(const std::string& data) {
  const std::string dir = data + "/kitti_seq00";
  const std::vector<Eigen::Isometry3d> poses = read_poses(dir + "/groundtruth/poses_frames0-5.txt");
  if (poses.size() < 6) {
    std::fprintf(stderr,
                 "uav_eval_mono_real: %s/groundtruth/poses_frames0-5.txt: %zu poses, need 6\n",
                 dir.c_str(), poses.size());
    return false;
  }
  Runtime& rt = testkit::fallback_runtime();
  const cv::Mat f0 = read_image_gray(dir + "/image_0/000000.png");
  StereoObstacleDetector stereo(rt, kitti_rig(f0.size()), {});
  const cv::Mat depth = stereo.detect(f0, read_image_gray(dir + "/image_1/000000.png")).depth;
  const PinholeCamera cam{cv::Matx33d(kFx, 0, kCx, 0, kFx, kCy, 0, 0, 1), cv::Mat()};
  MonoObstacleDetector mono(rt, cam);
  auto sift = cv::SIFT::create();
  for (int k = 1; k <= 5; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/image_0/%06d.png", k);
    const cv::Mat fk = read_image_gray(dir + name);
    Score ours, ref;
    const MonoResult r = mono.detect(f0, fk, poses[0], poses[k]);
    for (const auto& p : r.points)
      ours.add(poses[k] * Eigen::Vector3d(p.point.x, p.point.y, p.point.z), depth);
    for (const auto& p : opencv_points(*sift, cam, f0, fk, poses[0], poses[k])) ref.add(p, depth);
    const std::string pair = "KITTI 0-" + std::to_string(k);
    ours.print("ours", pair);
    ref.print("OpenCV SIFT", pair);
  }
  return true;
}

// cam0 pose (camera-to-world) of row `row` of the EuRoC pairs' ground truth (columns 9-15:
// cam0 t, q x y z w).
std::vector<Eigen::Isometry3d> euroc_cam0_poses(const std::string& path) {
  std::ifstream in(path);
  std::vector<Eigen::Isometry3d> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) v.push_back(std::atof(f.c_str()));
    if (v.size() < 16) continue;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(v[15], v[12], v[13], v[14]).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(v[9], v[10], v[11]);
    out.push_back(T);
  }
  return out;
}

// EuRoC V1_01 pairs: PREV -> CUR, CUR's stereo depth in its rectified left frame.
bool euroc(const std::string& data) {
  const std::string dir = data + "/euroc_v1_01_easy/pairs_with_poses";
  const auto poses = euroc_cam0_poses(dir + "/gt_at_frames_from_euroc_original.csv");
  if (poses.size() < 4) {
    std::fprintf(stderr, "uav_eval_mono_real: %s: %zu poses, need 4\n", dir.c_str(), poses.size());
    return false;
  }
  StereoCalibration calib =
      read_stereo_calibration(dir + "/sensorLeft.yaml", dir + "/sensorRight.yaml");
  const RectifiedStereo rect = make_rectification(calib);
  Runtime& rt = testkit::fallback_runtime();
  StereoObstacleDetector stereo(rt, calib, {});
  const PinholeCamera cam{calib.left.K, calib.left.D};
  MonoObstacleDetector mono(rt, cam);
  auto sift = cv::SIFT::create();
  for (const auto& [a, b] : {std::pair<int, int>{3, 2}, std::pair<int, int>{1, 0}}) {
    auto img = [&](const char* side, int i) {
      return read_image_gray(dir + "/" + side + "_img_" + std::to_string(i) + ".png");
    };
    const cv::Mat prev = img("left", a), cur = img("left", b);
    const cv::Mat depth = stereo.detect(cur, img("right", b)).depth;
    Score ours, ref;
    ours.K = ref.K = cv::Matx33d(rect.fx, 0, rect.cx, 0, rect.fy, rect.cy, 0, 0, 1);
    auto to_rect = [&](const Eigen::Vector3d& x_cur) {
      const cv::Vec3d r = rect.R1 * cv::Vec3d(x_cur.x(), x_cur.y(), x_cur.z());
      return Eigen::Vector3d(r[0], r[1], r[2]);
    };
    const MonoResult r = mono.detect(prev, cur, poses[a], poses[b]);
    for (const auto& p : r.points) ours.add(to_rect({p.point.x, p.point.y, p.point.z}), depth);
    for (const auto& p : opencv_points(*sift, cam, prev, cur, poses[a], poses[b]))
      ref.add(to_rect(poses[b].inverse() * p), depth);
    const std::string pair = "EuRoC img" + std::to_string(a) + " -> img" + std::to_string(b);
    ours.print("ours", pair);
    ref.print("OpenCV SIFT", pair);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? std::string(argv[1]) : testkit::data_dir();
  std::printf(
      "| frames | pipeline | points with stereo depth | median mono / stereo | median "
      "deviation from it | within 10 %% of it |\n|---|---|---|---|---|---|\n");
  const bool k = kitti(data), e = euroc(data);
  return k && e ? 0 : 2;
}
