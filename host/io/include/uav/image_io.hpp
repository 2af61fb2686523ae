// Image and file I/O with clear errors and no partial outputs.
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace uav {

/// Reads an image as 8-bit grey: colour is converted (BT.601 luma); 16-bit frames are scaled
/// by 2^-(bits - 8), where bits = `input_bits` when > 0, else the PNG's significant-bits
/// (sBIT) chunk when the file has one, else the highest set bit of the frame (at least 8): a
/// 12-bit sensor stored in the low bits of 16-bit PNGs keeps its 12 bits' range. Throws
/// Error{Io} naming the file when it is missing, unreadable, corrupt or empty, and
/// Error{InvalidArgument} for input_bits outside 0 or 8..16.
cv::Mat read_image_gray(const std::string& path, int input_bits = 0);

/// The one bit-depth rule of every reader and source: `m` (8- or 16-bit, 1, 3 or 4 channels)
/// as 8-bit grey, 16-bit scaled by 2^-(bits - 8) with bits = `input_bits` when > 0, else
/// the highest set bit of the frame (at least 8). `what` names the frame in errors.
cv::Mat to_gray8(const cv::Mat& m, int input_bits, const std::string& what);

/// Bits of a 16-bit frame (or pair: `b` may be empty) by the automatic rule: the highest set
/// bit over both, at least 8; 8 for 8-bit input.
int highest_set_bit(const cv::Mat& a, const cv::Mat& b = cv::Mat());

/// Reads a stereo pair as 8-bit grey with one bit depth for both (so both views scale alike):
/// `input_bits` when > 0, else the left PNG's sBIT chunk, else highest_set_bit of the pair.
/// Errors as read_image_gray.
void read_pair_gray(const std::string& left_path, const std::string& right_path, int input_bits,
                    cv::Mat& left, cv::Mat& right);

/// Significant bits of a PNG file's grey (or first colour) channel from its sBIT chunk; 0 when
/// the file is not a PNG or has no sBIT chunk.
int png_significant_bits(const std::string& path);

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
