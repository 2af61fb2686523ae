// Writing a StereoResult: result.json (contracts/stereo-result.schema.json) and the pictures
// and standard files a person or another tool wants.
#pragma once
#include <string>

#include "uav/stereo_detector.hpp"

namespace uav {

/// result.json content for one frame (one line of frames.jsonl when indent < 0).
/// Pixel coordinates are in the rectified left image ("pixel_frame": "rectified_left").
std::string stereo_result_json(const StereoResult& r, const StereoParams& p, int indent = 2);

/// Writes into `dir`: result.json, rectified_left.png, rectified_right.png, disparity.pfm
/// (px, 0 = invalid), depth.pfm (m, 0 = invalid), disparity16.png (x16), disparity_color.png,
/// overlay.png, points.ply, grid.png — those the result has data for. Each file is written
/// atomically; result.json last, so its presence means the set is complete.
void write_stereo_outputs(const std::string& dir, const StereoResult& r, const StereoParams& p);

/// The left image with each band's obstacles (box, id, distance), the feasible regions and
/// the steering direction drawn, with a legend. BGR.
cv::Mat stereo_overlay(const StereoResult& r);

/// Top-down picture of the height grid: cells shaded by height (risk as brightness), camera at
/// the bottom centre, 1 m rings. BGR.
cv::Mat grid_picture(const GridSummary& g);

}  // namespace uav
