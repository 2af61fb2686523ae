// The Middlebury 2001/2003 pairs of the shared data set, and the sad_disparity / cv::StereoBM
// settings the accuracy test and bench/eval_middlebury.cpp compare.
#pragma once
#include <opencv2/calib3d.hpp>
#include <string>
#include <vector>

#include "uav/image_io.hpp"
#include "uav/sad_disparity.hpp"

namespace uav::testkit {

/// One pair: its folder name, the ground-truth PNG scale and the disparity range searched
/// (a multiple of 16 above the largest true disparity, as StereoBM needs).
struct MiddleburyCase {
  const char* name;
  double gt_scale;  ///< true disparity = PNG value / gt_scale (0 = unknown)
  int num_disparities;
};

/// tsukuba (GT 5..14 px), venus (3..19.75), teddy (12.5..52.75), cones (5.5..55).
inline const std::vector<MiddleburyCase>& middlebury_cases() {
  static const std::vector<MiddleburyCase> c{
      {"tsukuba", 16, 16}, {"venus", 8, 32}, {"teddy", 4, 64}, {"cones", 4, 64}};
  return c;
}

struct MiddleburyPair {
  cv::Mat left, right;  ///< im2 (reference) and im6, grey CV_8UC1
  cv::Mat gt_px;        ///< CV_32FC1 disparity of the left view in pixels, 0 = unknown
};

/// Reads <data_dir>/middlebury/<name>/{im2,im6,disp2}.png; false when a file is missing.
inline bool load_middlebury(const std::string& data_dir, const MiddleburyCase& c,
                            MiddleburyPair& out) {
  const std::string dir = data_dir + "/middlebury/" + c.name + "/";
  try {
    out.left = read_image_gray(dir + "im2.png");
    out.right = read_image_gray(dir + "im6.png");
    cv::Mat gt = read_image_raw(dir + "disp2.png");
    if (gt.channels() > 1) cv::extractChannel(gt, gt, 0);  // equal channels
    gt.convertTo(out.gt_px, CV_32FC1, 1.0 / c.gt_scale);
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

/// Block size of both matchers on these quarter-size pairs.
constexpr int kMiddleburyBlock = 13;

/// Our settings: StereoBM's prefilter (XSOBEL, cap 31), block and range; the full
/// left-right check (1 px) removes most occlusion errors, which lets the uniqueness ratio
/// drop from StereoBM's 15 to 8 and buys back the density. (Without the left-right check and
/// at ratio 15 the two matchers agree to within 0.2 % on every pair. Blocks 11 to 15 give
/// the same picture; below 11 no one setting of ratio and check wins on all four pairs.)
inline SadParams middlebury_params(const MiddleburyCase& c) {
  SadParams p;
  p.num_disparities = c.num_disparities;
  p.block_size = kMiddleburyBlock;
  p.prefilter_cap = 31;
  p.texture_threshold = 10;
  p.uniqueness_ratio = 8;
  p.lr_max_diff = 1;
  p.subpixel = true;
  return p;
}

/// cv::StereoBM with the same prefilter, block size and range; its defaults otherwise
/// (texture threshold 10, uniqueness ratio 15, no left-right check, no speckle filter).
inline cv::Ptr<cv::StereoBM> middlebury_stereobm(const MiddleburyCase& c) {
  auto bm = cv::StereoBM::create(c.num_disparities, kMiddleburyBlock);
  bm->setPreFilterType(cv::StereoBM::PREFILTER_XSOBEL);
  bm->setPreFilterCap(31);
  return bm;
}

/// x16 fixed-point disparity (CV_16SC1) -> pixels, CV_32FC1, invalid (negative) -> 0.
inline cv::Mat disparity_px(const cv::Mat& disp16) {
  cv::Mat px;
  disp16.convertTo(px, CV_32FC1, 1.0 / 16);
  px.setTo(0, disp16 < 0);
  return px;
}

}  // namespace uav::testkit
