// Image and file I/O with clear errors and no partial outputs.
#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace uav {

/// The one bit-depth rule of every reader and source: the bits of the samples of a 16-bit
/// frame `a` (or pair a, b: both scale alike), which to_gray8 scales to 8 by 2^-(bits - 8).
/// * `input_bits` when > 0 (the --input-bits option);
/// * else the significant-bits (sBIT) chunk of the PNG file `png_path` when given and 8..16;
/// * else the highest set bit over the frame(s), at least 8: a 12-bit sensor stored in the low
///   bits of 16-bit samples keeps its 12 bits' contrast.
/// 8 when neither frame is 16-bit. Throws Error{InvalidArgument} for input_bits outside 0 or
/// 8..16.
int input_bit_depth(int input_bits, const cv::Mat& a, const cv::Mat& b = cv::Mat(),
                    const std::string& png_path = "");

/// Throws Error{InvalidArgument} naming input-bits when it is outside 0 (automatic) or 8..16.
void check_input_bits(int input_bits);

/// `m` (8-, 16-bit or float; 1, 3 or 4 channels) as 8-bit grey: colour converted (BT.601
/// luma), 16-bit scaled by 2^-(bits - 8) with bits = input_bit_depth(input_bits, m) (pass
/// the depth of a pair or file from input_bit_depth), float stretched to 0..255. `what` names
/// the frame in errors.
cv::Mat to_gray8(const cv::Mat& m, int input_bits, const std::string& what);

/// Bits of a 16-bit frame (or pair: `b` may be empty) by the automatic rule: the highest set
/// bit over both, at least 8; 8 for 8-bit input.
int highest_set_bit(const cv::Mat& a, const cv::Mat& b = cv::Mat());

/// Reads an image file as 8-bit grey (to_gray8) with the bits input_bit_depth gives for it
/// (with its sBIT chunk); `bits_used` (optional) gets them. Throws Error{Io} naming the file
/// when it is missing, unreadable, corrupt or empty, and Error{InvalidArgument} for input_bits
/// outside 0 or 8..16.
cv::Mat read_image_gray(const std::string& path, int input_bits = 0, int* bits_used = nullptr);

/// Reads a stereo pair as 8-bit grey with one bit depth for both (input_bit_depth of the pair
/// and the left file's sBIT), so both views scale alike; returns that depth. Errors as
/// read_image_gray.
int read_pair_gray(const std::string& left_path, const std::string& right_path, int input_bits,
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
