// sad_disparity/{opencl,fallback,opencv}/{320x240,640x480,752x480}: 64 disparities, block 9,
// XSOBEL prefilter cap 31, texture 10, uniqueness 15, left-right check 1, sub-pixel, on a
// synthetic textured pair (three planes at 8, 40 and 20 px). OpenCV: cv::StereoBM with the
// same parameters (speckle filter off).
#include <opencv2/calib3d.hpp>

#include "bench_support.hpp"
#include "support/stereo_pair.hpp"
#include "uav/sad_disparity.hpp"

namespace uav::bench {
namespace {

const bool registered = [] {
  register_op("sad_disparity", [](cv::Size size, Runtime* rt) -> Step {
    auto pair = std::make_shared<testkit::StereoPair>(
        testkit::stereo_pair({size.width, size.height, false}, 1, {8, 40, 20}, 3));
    auto dst = std::make_shared<cv::Mat>();
    const SadParams p;  // the defaults are the parameters above
    if (!rt) {
      cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(p.num_disparities, p.block_size);
      bm->setPreFilterType(cv::StereoBM::PREFILTER_XSOBEL);
      bm->setPreFilterCap(p.prefilter_cap);
      bm->setTextureThreshold(p.texture_threshold);
      bm->setUniquenessRatio(p.uniqueness_ratio);
      bm->setDisp12MaxDiff(p.lr_max_diff);
      bm->setSpeckleWindowSize(0);
      return [pair, dst, bm] { bm->compute(pair->left, pair->right, *dst); };
    }
    return [pair, dst, rt, p] { sad_disparity(*rt, pair->left, pair->right, *dst, p); };
  });
  return true;
}();

}  // namespace
}  // namespace uav::bench
