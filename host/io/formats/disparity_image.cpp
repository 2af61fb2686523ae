// Disparity and depth image files: 16-bit PNG x16 writer, disparity / depth readers (PFM or
// PNG), and the colour rendering of disparity.
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "uav/error.hpp"
#include "uav/formats.hpp"
#include "uav/image_io.hpp"

namespace uav {

namespace {

bool is_pfm(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".pfm";
}

// Non-finite and negative values -> 0 (invalid), in place.
void zero_invalid(cv::Mat& f) {
  for (int y = 0; y < f.rows; ++y) {
    float* p = f.ptr<float>(y);
    for (int x = 0; x < f.cols; ++x)
      if (!std::isfinite(p[x]) || p[x] < 0) p[x] = 0;
  }
}

// Disparity in pixels (CV_32F) from CV_32F or CV_16S x16.
cv::Mat disparity_pixels(const cv::Mat& d, const char* what) {
  cv::Mat f;
  if (d.type() == CV_16SC1)
    d.convertTo(f, CV_32F, 1.0 / 16.0);
  else if (d.type() == CV_32FC1)
    f = d.clone();
  else
    throw Error(ErrorCode::InvalidArgument,
                std::string(what) + ": disparity must be CV_16SC1 (x16) or CV_32FC1 (pixels)");
  return f;
}

// Grey stored as colour (some Middlebury 2001 ground truths) -> its first channel; a real
// colour image is an error.
cv::Mat single_channel(const cv::Mat& raw, const std::string& path) {
  if (raw.channels() == 1) return raw;
  std::vector<cv::Mat> planes;
  cv::split(raw, planes);
  for (std::size_t i = 1; i < planes.size(); ++i)
    if (i < 3 && cv::countNonZero(planes[i] != planes[0]) > 0)
      throw Error(ErrorCode::Io, path +
                                     ": disparity image must have one channel (or equal "
                                     "colour channels), has " +
                                     std::to_string(raw.channels()) + " that differ");
  return planes[0];
}

}  // namespace

void write_disparity16_png(const std::string& path, const cv::Mat& disparity) {
  if (disparity.empty())
    throw Error(ErrorCode::InvalidArgument, path + ": write_disparity16_png: empty disparity");
  cv::Mat out(disparity.size(), CV_16UC1);
  if (disparity.type() == CV_16SC1) {
    for (int y = 0; y < disparity.rows; ++y) {
      const short* s = disparity.ptr<short>(y);
      ushort* o = out.ptr<ushort>(y);
      for (int x = 0; x < disparity.cols; ++x) o[x] = s[x] > 0 ? ushort(s[x]) : 0;
    }
  } else if (disparity.type() == CV_32FC1) {
    for (int y = 0; y < disparity.rows; ++y) {
      const float* s = disparity.ptr<float>(y);
      ushort* o = out.ptr<ushort>(y);
      for (int x = 0; x < disparity.cols; ++x)
        o[x] = std::isfinite(s[x]) && s[x] > 0 ? cv::saturate_cast<ushort>(s[x] * 16.0f) : 0;
    }
  } else {
    throw Error(ErrorCode::InvalidArgument,
                path + ": write_disparity16_png: disparity must be CV_16SC1 (x16) or CV_32FC1");
  }
  write_image(path, out);
}

cv::Mat read_disparity_image(const std::string& path, double scale) {
  if (!(scale >= 0) || !std::isfinite(scale))
    throw Error(ErrorCode::InvalidArgument,
                path + ": disparity scale must be > 0 (or 0 for the default)");
  cv::Mat f;
  if (is_pfm(path)) {
    f = read_pfm(path);
    if (scale > 0) f /= scale;
  } else {
    const cv::Mat raw = single_channel(read_image_raw(path), path);
    if (scale == 0) {
      if (raw.depth() != CV_16U)
        throw Error(ErrorCode::InvalidArgument,
                    path + ": disparity scale needed for a " +
                        (raw.depth() == CV_8U ? std::string("8-bit") : std::string("non-16-bit")) +
                        " image (e.g. Middlebury 2001: 8, tsukuba: 16, cones/teddy: 4)");
      scale = 16;
    }
    raw.convertTo(f, CV_32F, 1.0 / scale);
  }
  zero_invalid(f);
  return f;
}

cv::Mat read_depth_image(const std::string& path, double png_units_per_metre) {
  if (!(png_units_per_metre > 0) || !std::isfinite(png_units_per_metre))
    throw Error(ErrorCode::InvalidArgument, path + ": depth PNG units per metre must be > 0");
  cv::Mat f;
  if (is_pfm(path)) {
    f = read_pfm(path);
  } else {
    const cv::Mat raw = read_image_raw(path);
    if (raw.type() != CV_16UC1)
      throw Error(ErrorCode::Io,
                  path + ": depth image must be a one-channel 16-bit PNG (mm) or PFM");
    raw.convertTo(f, CV_32F, 1.0 / png_units_per_metre);
  }
  zero_invalid(f);
  return f;
}

cv::Mat colorize_disparity(const cv::Mat& disparity, double max_disparity) {
  if (disparity.empty())
    throw Error(ErrorCode::InvalidArgument, "colorize_disparity: empty disparity");
  cv::Mat f = disparity_pixels(disparity, "colorize_disparity");
  cv::Mat valid(f.size(), CV_8UC1);
  double hi = max_disparity;
  for (int y = 0; y < f.rows; ++y) {
    const float* p = f.ptr<float>(y);
    uchar* v = valid.ptr<uchar>(y);
    for (int x = 0; x < f.cols; ++x) {
      v[x] = std::isfinite(p[x]) && p[x] > 0 ? 255 : 0;
      if (max_disparity <= 0 && v[x]) hi = std::max(hi, double(p[x]));
    }
  }
  if (!(hi > 0)) hi = 1;
  cv::Mat u8;
  f.setTo(0, valid == 0);
  f.convertTo(u8, CV_8U, 255.0 / hi);
  cv::Mat color;
  cv::applyColorMap(u8, color, cv::COLORMAP_TURBO);
  color.setTo(cv::Scalar::all(0), valid == 0);
  return color;
}

}  // namespace uav
