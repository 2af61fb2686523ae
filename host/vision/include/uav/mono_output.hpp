// Writing a MonoResult: result.json (contracts/mono-result.schema.json), points.csv,
// points.ply, matches.png and overlay.png.
#pragma once
#include <string>

#include "uav/mono_detector.hpp"

namespace uav {

/// result.json content.
std::string mono_result_json(const MonoResult& r, int indent = 2);

/// Writes every output of `uavision mono` into `dir` (atomically, result.json last).
void write_mono_outputs(const std::string& dir, const MonoResult& r, const cv::Mat& prev,
                        const cv::Mat& cur);

/// PREV and CUR side by side with match lines (MOPS green, SIFT orange). BGR.
cv::Mat matches_picture(const cv::Mat& a, const cv::Mat& b,
                        const std::vector<std::pair<cv::Point2f, cv::Point2f>>& green,
                        const std::vector<std::pair<cv::Point2f, cv::Point2f>>& orange = {});

}  // namespace uav
