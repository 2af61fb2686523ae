// sgm_disparity/d{64,128}/{opencl,fallback,opencv}/{320x240,640x480,752x480}: 4 paths against
// cv::StereoSGBM MODE_SGBM with the same disparity range, and sgm_disparity/d128x8/.../640x480:
// 8 paths against MODE_HH. Census 9x7, P1 10, P2 120, uniqueness 5, left-right check 3,
// sub-pixel, 3x3 median; OpenCV: block 5, P1 8*25, P2 32*25, uniqueness 10, disp12MaxDiff 1,
// speckle filter off. Synthetic textured pair (three planes at 8, 40 and 20 px).
#include <opencv2/calib3d.hpp>

#include "bench_support.hpp"
#include "support/stereo_pair.hpp"
#include "uav/sgm_disparity.hpp"

namespace uav::bench {
namespace {

MakeStep make(int ndisp, int paths) {
  return [ndisp, paths](cv::Size size, Runtime* rt) -> Step {
    auto pair = std::make_shared<testkit::StereoPair>(
        testkit::stereo_pair({size.width, size.height, false}, 1, {8, 40, 20}, 3));
    auto dst = std::make_shared<cv::Mat>();
    SgmParams p;
    p.num_disparities = ndisp;
    p.paths = paths;
    if (!rt) {
      auto sgbm =
          cv::StereoSGBM::create(0, ndisp, 5, 8 * 25, 32 * 25, 1, 0, 10, 0, 0,
                                 paths == 8 ? cv::StereoSGBM::MODE_HH : cv::StereoSGBM::MODE_SGBM);
      return [pair, dst, sgbm] { sgbm->compute(pair->left, pair->right, *dst); };
    }
    return [pair, dst, rt, p] { sgm_disparity(*rt, pair->left, pair->right, *dst, p); };
  };
}

const bool registered = [] {
  register_op("sgm_disparity/d64", make(64, 4));
  register_op("sgm_disparity/d128", make(128, 4));
  register_op("sgm_disparity/d128x8", make(128, 8), {"opencl", "fallback", "opencv"},
              {cv::Size(640, 480)});
  return true;
}();

}  // namespace
}  // namespace uav::bench
