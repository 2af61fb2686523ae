// Standard result files: PFM (Middlebury float maps), PLY point clouds, 16-bit disparity PNG
// (x16, OpenCV/DJI convention), depth images, and a colour rendering of disparity.
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace uav {

/// Writes a one-channel float image as PFM, atomically: header "Pf\n<w> <h>\n-1\n"
/// (negative scale = little-endian), then rows from the BOTTOM row to the top (Middlebury
/// convention). Accepts CV_32FC1 (any other depth is converted). By convention 0 = invalid.
/// Throws Error{InvalidArgument} for an empty or multi-channel image, Error{Io} on write.
void write_pfm(const std::string& path, const cv::Mat& image);

/// Reads a one-channel PFM ("Pf", either byte order) into CV_32FC1, top row first. Values are
/// returned as stored (Middlebury 2014 marks unknown pixels with +inf). Throws Error{Io}
/// naming the file for a missing file, a bad header ("PF" colour files included) or
/// truncated data.
cv::Mat read_pfm(const std::string& path);

/// Writes a PLY point cloud (MeshLab / CloudCompare): "vertex" with float x y z and, when
/// `bgr` is not empty, uchar red green blue. `bgr` holds colours in OpenCV's B, G, R order
/// (as read from an image) and must have one entry per point. binary = binary_little_endian,
/// else ascii. Atomic. Throws Error{InvalidArgument} for a size mismatch, Error{Io} on write.
void write_ply(const std::string& path, const std::vector<cv::Point3f>& xyz,
               const std::vector<cv::Vec3b>& bgr = {}, bool binary = true);

/// Writes the valid points of a CV_32FC3 point image (e.g. cv::reprojectImageTo3D output):
/// points with finite coordinates and z > 0 (and mask != 0 when `mask` is given, CV_8UC1).
/// `color` is empty, CV_8UC1 (grey) or CV_8UC3 (BGR), same size. Returns the points written.
std::size_t write_ply_image(const std::string& path, const cv::Mat& xyz, const cv::Mat& color,
                            const cv::Mat& mask = cv::Mat(), bool binary = true);

/// Writes disparity as a 16-bit PNG holding disparity x 16 (OpenCV/DJI fixed point), 0 =
/// invalid. Input: CV_16S fixed point (x16, as cv::StereoBM gives; <= 0 -> 0) or CV_32F in
/// pixels (<= 0 or non-finite -> 0; rounded to the nearest 1/16, saturated at 65535). Atomic.
void write_disparity16_png(const std::string& path, const cv::Mat& disparity);

/// Reads a disparity map as CV_32FC1 in pixels, 0 = invalid. PFM: as stored (non-finite or
/// negative -> 0), divided by `scale` when it is given (> 0). PNG/other: value / scale, where
/// scale defaults to 16 for 16-bit images (the x16 convention); 8-bit images need `scale`
/// (e.g. Middlebury 2001: 8, tsukuba: 16) and throw Error{InvalidArgument} without it.
/// Grey stored as 3 equal colour channels is accepted; a real colour image throws Error{Io}.
cv::Mat read_disparity_image(const std::string& path, double scale = 0);

/// Reads a depth map as CV_32FC1 metres, 0 = invalid: PFM in metres (non-finite or negative
/// -> 0), or a 16-bit PNG in units of 1 / png_units_per_metre m (default millimetres).
/// Throws Error{Io} for an unreadable file or an 8-bit / multi-channel image.
cv::Mat read_depth_image(const std::string& path, double png_units_per_metre = 1000.0);

/// Colour rendering of a disparity map (CV_32F pixels, or CV_16S x16): cv::COLORMAP_TURBO over
/// [0, max_disparity] (max_disparity <= 0: the largest valid value), invalid (<= 0 or
/// non-finite) black. Returns CV_8UC3 BGR.
cv::Mat colorize_disparity(const cv::Mat& disparity, double max_disparity = 0);

}  // namespace uav
