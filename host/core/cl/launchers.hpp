// OpenCL launchers, one per operation: same arguments as the public op, return false when the
// kernel does not support the configuration (the op then runs its fallback).
#pragma once
#include <opencv2/core.hpp>

#include "uav/band_mask.hpp"
#include "uav/box_filter.hpp"
#include "uav/depth.hpp"
#include "uav/gaussian.hpp"
#include "uav/harris.hpp"
#include "uav/match.hpp"
#include "uav/morphology.hpp"
#include "uav/pyramid.hpp"
#include "uav/remap.hpp"
#include "uav/runtime.hpp"
#include "uav/sad_disparity.hpp"
#include "uav/sgm_disparity.hpp"
#include "uav/threshold.hpp"

namespace uav::cl_launch {

bool box_filter(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const BoxFilterParams& p);
bool match_descriptors(Runtime& rt, const cv::Mat& query, const cv::Mat& train,
                       std::vector<KnnMatch>& out, const MatchParams& p);
bool gaussian_blur(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const GaussianParams& p);
bool sift_scale_space(Runtime& rt, const cv::Mat& src, ScaleSpace& out,
                      const SiftScaleSpaceParams& p);
bool mops_pyramid(Runtime& rt, const cv::Mat& src, std::vector<cv::Mat>& levels,
                  const MopsPyramidParams& p);
bool harris_response(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const HarrisParams& p);
/// Fills `corners` (the public op returns them).
bool harris_nms(Runtime& rt, const cv::Mat& response, float threshold,
                std::vector<Corner>& corners);
bool threshold(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const ThresholdParams& p);
bool morphology(Runtime& rt, const cv::Mat& src, cv::Mat& dst, const MorphParams& p);
bool disparity_to_depth(Runtime& rt, const cv::Mat& disp16, cv::Mat& depth, const DepthParams& p);
bool band_masks(Runtime& rt, const cv::Mat& depth, const std::vector<float>& max_distances_m,
                std::vector<cv::Mat>& masks, const BandMaskParams& p);
bool sad_disparity(Runtime& rt, const cv::Mat& left, const cv::Mat& right, cv::Mat& disparity,
                   const SadParams& p);
bool sgm_disparity(Runtime& rt, const cv::Mat& left, const cv::Mat& right, cv::Mat& disparity,
                   const SgmParams& p);
bool remap_bilinear(Runtime& rt, const cv::Mat& src, const cv::Mat& map_x, const cv::Mat& map_y,
                    cv::Mat& dst);

}  // namespace uav::cl_launch
