// Image and file I/O with clear errors and no partial outputs.
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace uav {

/// Reads an image as 8-bit grey: colour is converted (BT.601 luma), 16-bit is scaled by
/// 1/256. Throws Error{Io} naming the file when it is missing, unreadable, corrupt or empty.
cv::Mat read_image_gray(const std::string& path);

/// Reads an image keeping depth and channels (e.g. 16-bit disparity PNG). Throws Error{Io}.
cv::Mat read_image_raw(const std::string& path);

/// Writes an image (format from the extension) to `path` atomically: into a temporary file
/// beside it, then renamed. Throws Error{Io} naming the file on any failure; nothing is left
/// behind at `path` then. `params`: cv::imwrite flags (e.g. cv::IMWRITE_JPEG_QUALITY, 90).
void write_image(const std::string& path, const cv::Mat& image,
                 const std::vector<int>& params = {});

/// Writes `bytes` to `path` atomically (temporary file + rename). Throws Error{Io}.
void write_file(const std::string& path, const std::string& bytes);

/// Creates directory `dir` (and parents) and checks it is writable. Throws Error{Io}.
void ensure_output_dir(const std::string& dir);

}  // namespace uav
