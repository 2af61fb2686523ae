// Option value parsing with errors that name the flag.
#include "arg_parsing.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "uav/error.hpp"

namespace uav::cli {

namespace {

[[noreturn]] void bad(const std::string& flag, const std::string& text, const char* want) {
  throw Error(ErrorCode::InvalidArgument, flag + " '" + text + "': expected " + want);
}

double to_double(const std::string& flag, const std::string& item, const char* want) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(item, &used);
  } catch (const std::exception&) {
    bad(flag, item, want);
  }
  if (used != item.size() || !std::isfinite(v)) bad(flag, item, want);
  return v;
}

}  // namespace

std::vector<double> parse_double_list(const std::string& flag, const std::string& text) {
  std::vector<double> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ','))
    out.push_back(to_double(flag, item, "comma-separated numbers, e.g. 2.0,4.5"));
  if (out.empty()) bad(flag, text, "comma-separated numbers, e.g. 2.0,4.5");
  return out;
}

int parse_int_or_off(const std::string& flag, const std::string& text, int off_value) {
  if (text == "off") return off_value;
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(text, &used);
  } catch (const std::exception&) {
    bad(flag, text, "an integer or 'off'");
  }
  if (used != text.size()) bad(flag, text, "an integer or 'off'");
  return v;
}

cv::Size parse_size(const std::string& flag, const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < 1 || h < 1 || w > 16384 || h > 16384)
    bad(flag, text, "WxH, e.g. 640x480");
  return {w, h};
}

CLI::Validator odd_in_range(int lo, int hi) {
  const std::string want = "an odd integer in " + std::to_string(lo) + ".." + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, want](std::string& s) -> std::string {
        std::size_t used = 0;
        int v = 0;
        try {
          v = std::stoi(s, &used);
        } catch (const std::exception&) {
          return "'" + s + "': expected " + want;
        }
        if (used != s.size() || v < lo || v > hi || v % 2 == 0)
          return "'" + s + "': expected " + want;
        return "";
      },
      want);
}

cv::Vec3d parse_vec3(const std::string& flag, const std::string& text) {
  std::vector<double> v = parse_double_list(flag, text);
  if (v.size() != 3) bad(flag, text, "three numbers X,Y,Z");
  return {v[0], v[1], v[2]};
}

}  // namespace uav::cli
