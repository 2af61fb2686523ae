// match_descriptors/{opencl,fallback,opencv}/{320x240,640x480,752x480}: two nearest neighbours
// of N x 128 SIFT-like descriptors against N, where the size stands for the features such an
// image gives (500, 2000, 2300); OpenCV: cv::BFMatcher(NORM_L2).knnMatch with k = 2.
// match_descriptors_epipolar/{opencl,fallback}/640x480: the same with a 2 px epipolar band
// (2000 points seen from two known poses).
#include <opencv2/features2d.hpp>

#include "bench_support.hpp"
#include "support/match_scene.hpp"
#include "uav/match.hpp"
#include "uav/match_select.hpp"

namespace uav::bench {
namespace {

constexpr int kDim = 128;

int features_for(cv::Size size) {
  return size.width <= 320 ? 500 : size.width <= 640 ? 2000 : 2300;
}

const bool registered = [] {
  register_op("match_descriptors", [](cv::Size size, Runtime* rt) -> Step {
    const int n = features_for(size);
    auto q = std::make_shared<cv::Mat>(testkit::random_sift_descriptors(n, kDim, 1));
    auto t = std::make_shared<cv::Mat>(testkit::random_sift_descriptors(n, kDim, 2));
    if (!rt) {
      auto out = std::make_shared<std::vector<std::vector<cv::DMatch>>>();
      auto matcher = cv::BFMatcher::create(cv::NORM_L2);
      return [q, t, out, matcher] { matcher->knnMatch(*q, *t, *out, 2); };
    }
    auto out = std::make_shared<std::vector<KnnMatch>>();
    return [q, t, out, rt] { match_descriptors(*rt, *q, *t, *out); };
  });

  register_op("match_descriptors_epipolar",
              [](cv::Size size, Runtime* rt) -> Step {
                const int n = features_for(size);
                const testkit::TwoViewScene s = testkit::make_two_view_scene(n, 3);
                auto q = std::make_shared<cv::Mat>(testkit::random_sift_descriptors(n, kDim, 1));
                auto t = std::make_shared<cv::Mat>(testkit::random_sift_descriptors(n, kDim, 2));
                auto f = std::make_shared<EpipolarFilter>();
                f->F = fundamental_from_poses(s.K, s.R_a, s.t_a, s.R_b, s.t_b);
                f->query_points = s.pa;
                f->train_points = s.pb;
                auto out = std::make_shared<std::vector<KnnMatch>>();
                return [q, t, f, out, rt] {
                  MatchParams p;
                  p.epipolar = f.get();
                  match_descriptors(*rt, *q, *t, *out, p);
                };
              },
              {"opencl", "fallback"}, {cv::Size(640, 480)});
  return true;
}();

}  // namespace
}  // namespace uav::bench
