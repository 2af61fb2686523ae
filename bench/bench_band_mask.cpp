// band_mask/{opencl,fallback,opencv}/{320x240,640x480,752x480}: the stereo pipeline's masks for
// two bands (2.0 and 4.5 m) of a synthetic depth map with default cleaning (mean 5, >= 128,
// erode 3, dilate 3); OpenCV: the same chain of calls per band (inRange, boxFilter, threshold,
// erode, dilate).
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "bench_support.hpp"
#include "support/synthetic_depth.hpp"
#include "uav/band_mask.hpp"

namespace uav::bench {
namespace {

const std::vector<float> kBands{2.0f, 4.5f};

const bool registered = [] {
  register_op("band_mask", [](cv::Size size, Runtime* rt) -> Step {
    auto depth =
        std::make_shared<cv::Mat>(testkit::synthetic_depth({size.width, size.height, false}, 1));
    auto masks = std::make_shared<std::vector<cv::Mat>>();
    const BandMaskParams p;
    if (!rt) {
      auto tmp = std::make_shared<std::vector<cv::Mat>>(3);
      return [depth, masks, tmp, p] {
        const cv::Mat ke =
            cv::getStructuringElement(cv::MORPH_RECT, {p.erode_ksize, p.erode_ksize});
        const cv::Mat kd =
            cv::getStructuringElement(cv::MORPH_RECT, {p.dilate_ksize, p.dilate_ksize});
        masks->resize(kBands.size());
        std::vector<cv::Mat>& t = *tmp;
        for (std::size_t b = 0; b < kBands.size(); ++b) {
          // 0 < z < t as one closed-range call (the floats just inside 0 and t).
          cv::inRange(*depth, std::nextafter(0.0f, 1.0f), std::nextafter(kBands[b], 0.0f), t[0]);
          cv::boxFilter(t[0], t[1], -1, cv::Size(p.mean_ksize, p.mean_ksize), cv::Point(-1, -1),
                        true, cv::BORDER_REPLICATE);
          cv::threshold(t[1], t[2], p.mean_threshold - 0.5, 255, cv::THRESH_BINARY);
          cv::erode(t[2], t[0], ke);
          cv::dilate(t[0], (*masks)[b], kd);
        }
      };
    }
    return [depth, masks, rt, p] { band_masks(*rt, *depth, kBands, *masks, p); };
  });
  return true;
}();

}  // namespace
}  // namespace uav::bench
