// mono_pipeline/{opencl,fallback,opencv}/640x480: the rendered moving-camera pairs of
// mono_scenes.hpp (seeds 1000-1019: near weakly textured boxes, open frames of three shapes,
// far textured obstacles, texture scales varying), one pair per iteration in turn, to
// triangulated points. Ours: MonoObstacleDetector (MOPS and SIFT on both frames,
// epipolar-constrained matching, refinement, triangulation, silhouettes, merge).
// OpenCV: cv::SIFT on both frames + BFMatcher 2-NN + ratio 0.6 + triangulatePoints.
// mono_pipeline_sequential: ours with the branches one after the other (`--sequential`);
// mono_pipeline_upsample: ours with SIFT's initial doubling on (MonoParams' default is off).
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>

#include "bench_support.hpp"
#include "mono_scenes.hpp"
#include "support/opencv_mono_reference.hpp"
#include "uav/mono_detector.hpp"

namespace uav::bench {
namespace {

constexpr unsigned kFirstSeed = 1000;
constexpr int kPairs = 20;

struct Pair {
  MonoScene scene;
  cv::Mat P_prev, P_cur;  ///< 3x4 world -> pixel projections for triangulatePoints
};

// The pairs, rendered once per size for every benchmark of this file.
const std::vector<Pair>& pairs(cv::Size size) {
  static std::map<std::pair<int, int>, std::vector<Pair>> cache;
  auto& v = cache[{size.width, size.height}];
  if (v.empty())
    for (int i = 0; i < kPairs; ++i) {
      Pair p;
      p.scene = render_mono_scene(kFirstSeed + unsigned(i), size);
      p.P_prev = testkit::projection_matrix(p.scene.camera, p.scene.pose_prev);
      p.P_cur = testkit::projection_matrix(p.scene.camera, p.scene.pose_cur);
      v.push_back(std::move(p));
    }
  return v;
}

MakeStep make(bool upsample, bool concurrent) {
  return [upsample, concurrent](cv::Size size, Runtime* rt) -> Step {
    const std::vector<Pair>* set = &pairs(size);
    auto next = std::make_shared<std::size_t>(0);
    if (!rt) {
      auto sift = cv::SIFT::create();
      return [set, next, sift]() mutable {
        const Pair& f = (*set)[(*next)++ % set->size()];
        const cv::Mat X = testkit::opencv_sift_triangulate(
            *sift, f.scene.pair.prev.image, f.scene.pair.cur.image, f.P_prev, f.P_cur);
        benchmark::DoNotOptimize(X.data);
      };
    }
    MonoParams p;
    p.sift.upsample = upsample;
    p.concurrent = concurrent;
    // Every pair is rendered with the same camera.
    auto det = std::make_shared<MonoObstacleDetector>(*rt, (*set)[0].scene.camera, p);
    return [set, next, det] {
      const MonoScene& f = (*set)[(*next)++ % set->size()].scene;
      benchmark::DoNotOptimize(
          det->detect(f.pair.prev.image, f.pair.cur.image, f.pose_prev, f.pose_cur));
    };
  };
}

const bool registered = [] {
  register_op("mono_pipeline", make(false, true), {"opencl", "fallback", "opencv"}, {{640, 480}});
  register_op("mono_pipeline_sequential", make(false, false), {"opencl", "fallback"}, {{640, 480}});
  register_op("mono_pipeline_upsample", make(true, true), {"opencl", "fallback"}, {{640, 480}});
  return true;
}();

}  // namespace
}  // namespace uav::bench
