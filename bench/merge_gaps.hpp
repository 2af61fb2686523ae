// What the matcher's disparity holds in the background between obstacles that one detection
// merged: the gap pixels of the detection's mask (truly farther than the band), their matcher
// error against the rendered disparity, the share the left-right check left empty, how far
// they lie from the merged obstacles' edges and how much texture they have.
#pragma once
#include <string>
#include <vector>

#include "support/stereo_scoring.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/synth.hpp"

namespace uav::bench {

/// Counts over the gap pixels of one merged detection.
struct MergeGap {
  int pixels = 0;       ///< mask pixels of the detection whose true depth is beyond the band
  int invalid = 0;      ///< of those, the matcher left empty (then the mask filters added them)
  int filled = 0;       ///< read nearer than the truth by more than 1 px
  int near_edge = 0;    ///< within 3 px of a merged obstacle (a fattened edge)
  int low_texture = 0;  ///< 5x5 mean of |I(x+1) - I(x-1)| + |I(y+1) - I(y-1)| below 6
  int width_px = 0;     ///< widest run of gap pixels along a row
  std::string text;     ///< one line
};

/// The gap of detection `detection` of `band` in `r` (the matcher's result), which covers the
/// truths `merged` (indices into `truths`); `true_disparity` is SynthStereo::disparity.
MergeGap merge_gap(const synth::SynthView& view, const cv::Mat& true_disparity,
                   const StereoResult& r, std::size_t band, std::size_t detection,
                   const std::vector<testkit::BandTruth>& truths, const std::vector<int>& merged);

}  // namespace uav::bench
