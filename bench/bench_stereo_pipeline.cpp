// stereo_pipeline/{opencl,fallback,fallback_sad,opencv,opencv_sgbm}/{320x240,752x480}: one
// frame of a rendered scene from the images in memory to the obstacles. Ours:
// StereoObstacleDetector with its defaults (SGM, the rig's disparity range, left-right check,
// ground plane, bands, obstacles, feasible regions, 3-D grid); fallback_sad: the same with
// --matcher sad. OpenCV: the same steps it has functions for - StereoBM (same prefilter,
// block, range, uniqueness, texture) or, opencv_sgbm, StereoSGBM (block 5, P1 8*25, P2 32*25,
// uniqueness 10, MODE_SGBM, same range), depth, per band threshold + boxFilter + threshold +
// erode + dilate, connected components and contours - without ground or feasible regions.
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_support.hpp"
#include "support/test_support.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/synth.hpp"

namespace uav::bench {
namespace {

struct Frame {
  synth::SynthCamera cam;
  cv::Mat left, right;
};

std::shared_ptr<Frame> render(cv::Size size) {
  auto f = std::make_shared<Frame>();
  f->cam = synth::SynthCamera::make(size, 0.7 * size.width, 0.12);
  synth::RenderOptions ro;
  ro.noise_sigma = 1.5;
  auto st = synth::render_stereo(synth::random_scene(105), f->cam, ro);
  f->left = st.left.image;
  f->right = st.right.image;
  return f;
}

void opencv_pipeline(const Frame& f, const StereoParams& p, cv::Ptr<cv::StereoMatcher>& bm) {
  cv::Mat disp, depth, mask, mean, clean, labels, stats, centroids;
  bm->compute(f.left, f.right, disp);
  disp.convertTo(depth, CV_32F, 1.0 / 16.0);
  cv::Mat valid = depth > 0;
  cv::divide(f.cam.fx * f.cam.baseline, depth, depth);
  depth.setTo(0, ~valid);
  for (double band : p.bands.distances_m) {
    cv::Mat closer = (depth > 0) & (depth < band);
    cv::boxFilter(closer, mean, -1, cv::Size(p.bands.mean_ksize, p.bands.mean_ksize),
                  cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
    cv::threshold(mean, mask, 127, 255, cv::THRESH_BINARY);
    cv::erode(
        mask, clean,
        cv::getStructuringElement(cv::MORPH_RECT, {p.bands.erode_ksize, p.bands.erode_ksize}));
    cv::dilate(
        clean, clean,
        cv::getStructuringElement(cv::MORPH_RECT, {p.bands.dilate_ksize, p.bands.dilate_ksize}));
    const int n = cv::connectedComponentsWithStats(clean, labels, stats, centroids);
    for (int i = 1; i < n; ++i) {
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(labels == i, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      for (auto& c : contours) benchmark::DoNotOptimize(cv::boundingRect(c));
    }
  }
}

const bool registered = [] {
  register_op("stereo_pipeline",
              [](cv::Size size, Runtime* rt) -> Step {
                auto f = render(size);
                StereoParams p;
                const StereoCalibration calib = synth::rectified_calibration(f->cam);
                const std::string backend = current_backend();
                if (!rt) {
                  const int ndisp = StereoObstacleDetector(testkit::fallback_runtime(), calib, p)
                                        .disparity_range()
                                        .num_disparities;
                  cv::Ptr<cv::StereoMatcher> m;
                  if (backend == "opencv_sgbm") {
                    m = cv::StereoSGBM::create(0, ndisp, 5, 8 * 25, 32 * 25, 1, 0, 10, 0, 0,
                                               cv::StereoSGBM::MODE_SGBM);
                  } else {
                    auto bm = cv::StereoBM::create(ndisp, p.matcher.sad.block_size);
                    bm->setPreFilterType(cv::StereoBM::PREFILTER_XSOBEL);
                    bm->setPreFilterCap(p.matcher.sad.prefilter_cap);
                    bm->setTextureThreshold(p.matcher.sad.texture_threshold);
                    bm->setUniquenessRatio(p.matcher.sad.uniqueness_ratio);
                    bm->setSpeckleWindowSize(0);
                    m = bm;
                  }
                  return [f, p, m]() mutable { opencv_pipeline(*f, p, m); };
                }
                if (backend == "fallback_sad") p.matcher.kind = StereoMatcher::Sad;
                auto det = std::make_shared<StereoObstacleDetector>(*rt, calib, p);
                return [f, det] { benchmark::DoNotOptimize(det->detect(f->left, f->right)); };
              },
              {"opencl", "fallback", "fallback_sad", "opencv", "opencv_sgbm"},
              {{320, 240}, {752, 480}});
  return true;
}();

}  // namespace
}  // namespace uav::bench
