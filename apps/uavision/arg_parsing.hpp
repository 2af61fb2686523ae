// Parsing of option values the CLI11 validators do not cover (lists, "N|off", WxH).
#pragma once
#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace uav::cli {

/// "2.0,4.5" -> {2.0, 4.5}; throws Error{InvalidArgument} naming `flag`.
std::vector<double> parse_double_list(const std::string& flag, const std::string& text);
/// "N" -> N, "off" -> `off_value`; throws Error{InvalidArgument} naming `flag`.
int parse_int_or_off(const std::string& flag, const std::string& text, int off_value);
/// "640x480" -> Size; throws Error{InvalidArgument} naming `flag`.
cv::Size parse_size(const std::string& flag, const std::string& text);
/// "X,Y,Z" -> Vec3d; throws Error{InvalidArgument} naming `flag`.
cv::Vec3d parse_vec3(const std::string& flag, const std::string& text);
/// CLI11 check: an odd integer in [lo, hi] (window sizes).
CLI::Validator odd_in_range(int lo, int hi);

}  // namespace uav::cli
