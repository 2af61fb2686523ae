// mono_pipeline/{opencl,fallback,opencv}/640x480: one rendered moving-camera pair with known
// poses to triangulated points. Ours: MonoObstacleDetector (MOPS and SIFT on both frames,
// epipolar-constrained matching, refinement, triangulation, merge). OpenCV: cv::SIFT on both
// frames + BFMatcher 2-NN + ratio 0.6 + triangulatePoints. mono_pipeline_upsample: ours with
// SIFT's initial doubling on (MonoParams' default is off).
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>

#include "bench_support.hpp"
#include "support/opencv_mono_reference.hpp"
#include "uav/mono_detector.hpp"
#include "uav/poses.hpp"
#include "uav/synth.hpp"

namespace uav::bench {
namespace {

struct Pair {
  PinholeCamera cam;
  cv::Mat prev, cur;
  Eigen::Isometry3d pose_prev, pose_cur;
  cv::Mat P_prev, P_cur;  ///< 3x4 world -> pixel projections for triangulatePoints
};

cv::Mat projection(const PinholeCamera& cam, const Eigen::Isometry3d& cam_to_world) {
  const Eigen::Matrix<double, 3, 4> P = cam_to_world.inverse().matrix().topRows<3>();
  cv::Mat m(3, 4, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m.at<double>(r, c) = P(r, c);
  return cv::Mat(cam.K) * m;
}

std::shared_ptr<Pair> render(cv::Size size) {
  auto p = std::make_shared<Pair>();
  const auto cam = synth::SynthCamera::make(size, 0.7 * size.width, 0.12);
  synth::RenderOptions ro;
  ro.noise_sigma = 1.5;
  const auto pair = synth::render_mono_pair(synth::random_scene(3), cam, 3, {}, ro);
  p->cam = {cv::Matx33d(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1), cv::Mat()};
  p->prev = pair.prev.image;
  p->cur = pair.cur.image;
  p->pose_prev = to_isometry(pair.prev_pose);
  p->pose_cur = to_isometry(pair.cur_pose);
  p->P_prev = projection(p->cam, p->pose_prev);
  p->P_cur = projection(p->cam, p->pose_cur);
  return p;
}

void opencv_pipeline(const Pair& f, cv::Ptr<cv::SIFT>& sift) {
  const cv::Mat X = testing::opencv_sift_triangulate(*sift, f.prev, f.cur, f.P_prev, f.P_cur);
  benchmark::DoNotOptimize(X.data);
}

MakeStep make(bool upsample) {
  return [upsample](cv::Size size, Runtime* rt) -> Step {
    auto f = render(size);
    if (!rt) {
      auto sift = cv::SIFT::create();
      return [f, sift]() mutable { opencv_pipeline(*f, sift); };
    }
    MonoParams p;
    if (upsample) p.sift.upsample = true;
    auto det = std::make_shared<MonoObstacleDetector>(*rt, f->cam, p);
    return [f, det] {
      benchmark::DoNotOptimize(det->detect(f->prev, f->cur, f->pose_prev, f->pose_cur));
    };
  };
}

const bool registered = [] {
  register_op("mono_pipeline", make(false), {"opencl", "fallback", "opencv"}, {{640, 480}});
  register_op("mono_pipeline_upsample", make(true), {"opencl", "fallback"}, {{640, 480}});
  return true;
}();

}  // namespace
}  // namespace uav::bench
