// Image reading (grey conversion) and atomic writes (temporary name, then rename).
#include "uav/image_io.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "uav/error.hpp"

namespace uav {

namespace fs = std::filesystem;

namespace {

std::string temp_name(const std::string& path) {
  fs::path p(path);
  return (p.parent_path() / ("." + p.filename().string() + ".tmp")).string();
}

void check_readable(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(ErrorCode::Io, path + ": no such file");
  if (fs::is_directory(path, ec)) throw Error(ErrorCode::Io, path + ": is a directory");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(ErrorCode::Io, path + ": cannot open (" + std::strerror(errno) + ")");
}

}  // namespace

cv::Mat read_image_raw(const std::string& path) {
  check_readable(path);
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw Error(ErrorCode::Io, path + ": cannot decode image (" + e.what() + ")");
  }
  if (m.empty())
    throw Error(ErrorCode::Io,
                path + ": not a readable image (corrupt, truncated or unknown format)");
  return m;
}

int png_significant_bits(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  unsigned char sig[8];
  if (!f.read(reinterpret_cast<char*>(sig), 8)) return 0;
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (std::memcmp(sig, kPng, 8) != 0) return 0;
  // Chunks: length (4, big-endian), type (4), data, CRC (4); sBIT comes before IDAT.
  for (int chunk = 0; chunk < 64; ++chunk) {
    unsigned char head[8];
    if (!f.read(reinterpret_cast<char*>(head), 8)) return 0;
    const std::uint32_t len = std::uint32_t(head[0]) << 24 | std::uint32_t(head[1]) << 16 |
                              std::uint32_t(head[2]) << 8 | head[3];
    const std::string type(reinterpret_cast<char*>(head + 4), 4);
    if (type == "IDAT" || type == "IEND" || len > (1u << 28)) return 0;
    if (type == "sBIT") {
      unsigned char bits = 0;
      if (len < 1 || !f.read(reinterpret_cast<char*>(&bits), 1)) return 0;
      return bits;
    }
    f.seekg(std::streamoff(len) + 4, std::ios::cur);
  }
  return 0;
}

cv::Mat to_gray8(const cv::Mat& in, int input_bits, const std::string& what) {
  cv::Mat m = in;
  if (m.channels() == 3) cv::cvtColor(m, m, cv::COLOR_BGR2GRAY);
  if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2GRAY);
  if (m.channels() != 1)
    throw Error(ErrorCode::Io,
                what + ": unsupported channel count " + std::to_string(m.channels()));
  if (m.depth() == CV_16U) {
    const int bits = input_bit_depth(input_bits, m);
    m.convertTo(m, CV_8U, 1.0 / double(1 << (bits - 8)));
  } else if (m.depth() == CV_32F || m.depth() == CV_64F) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(m, &lo, &hi);
    m.convertTo(m, CV_8U, hi > lo ? 255.0 / (hi - lo) : 1.0, hi > lo ? -lo * 255.0 / (hi - lo) : 0);
  } else if (m.depth() != CV_8U) {
    m.convertTo(m, CV_8U);
  }
  return m;
}

int highest_set_bit(const cv::Mat& a, const cv::Mat& b) {
  double hi = 0;
  for (const cv::Mat* m : {&a, &b}) {
    if (m->empty() || m->depth() != CV_16U) continue;
    double v = 0;
    cv::minMaxLoc(m->reshape(1), nullptr, &v);
    hi = std::max(hi, v);
  }
  int bits = 8;
  while (bits < 16 && hi >= double(1 << bits)) ++bits;
  return bits;
}

void check_input_bits(int input_bits) {
  if (input_bits != 0 && (input_bits < 8 || input_bits > 16))
    throw Error(ErrorCode::InvalidArgument,
                "input-bits: " + std::to_string(input_bits) + " is outside 8..16 (0 = automatic)");
}

int input_bit_depth(int input_bits, const cv::Mat& a, const cv::Mat& b,
                    const std::string& png_path) {
  check_input_bits(input_bits);
  if (a.depth() != CV_16U && b.depth() != CV_16U) return 8;
  if (input_bits > 0) return input_bits;
  if (!png_path.empty()) {
    const int sbit = png_significant_bits(png_path);
    if (sbit >= 8 && sbit <= 16) return sbit;
  }
  return highest_set_bit(a, b);
}

int read_pair_gray(const std::string& left_path, const std::string& right_path, int input_bits,
                   cv::Mat& left, cv::Mat& right) {
  const cv::Mat l = read_image_raw(left_path), r = read_image_raw(right_path);
  const int bits = input_bit_depth(input_bits, l, r, left_path);
  left = to_gray8(l, bits, left_path);
  right = to_gray8(r, bits, right_path);
  return bits;
}

cv::Mat read_image_gray(const std::string& path, int input_bits, int* bits_used) {
  const cv::Mat m = read_image_raw(path);
  const int bits = input_bit_depth(input_bits, m, cv::Mat(), path);
  if (bits_used) *bits_used = bits;
  return to_gray8(m, bits, path);
}

void write_image(const std::string& path, const cv::Mat& image, const std::vector<int>& params) {
  if (image.empty())
    throw Error(ErrorCode::InvalidArgument, path + ": refusing to write an empty image");
  const std::string ext = fs::path(path).extension().string();
  std::vector<uchar> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(ext, image, bytes, params);
  } catch (const cv::Exception& e) {
    throw Error(ErrorCode::Io, path + ": cannot encode image (" + e.what() + ")");
  }
  if (!ok) throw Error(ErrorCode::Io, path + ": cannot encode image as " + ext);
  write_file(path, std::string(bytes.begin(), bytes.end()));
}

void write_file(const std::string& path, const std::string& bytes) {
  const std::string tmp = temp_name(path);
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw Error(ErrorCode::Io, path + ": cannot create (" + std::strerror(errno) + ")");
    const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const int werr = errno;
    const bool flushed = std::fflush(f) == 0;
    const int ferr = errno;
    const bool closed = std::fclose(f) == 0;
    if (!wrote || !flushed || !closed) {
      std::remove(tmp.c_str());
      throw Error(ErrorCode::Io, path + ": write failed (" +
                                     std::strerror(!wrote     ? werr
                                                   : !flushed ? ferr
                                                              : errno) +
                                     ")");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw Error(ErrorCode::Io, path + ": cannot rename temporary file (" + ec.message() + ")");
  }
}

void ensure_output_dir(const std::string& dir) {
  std::error_code ec;
  if (dir.empty()) throw Error(ErrorCode::InvalidArgument, "--out: empty directory name");
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw Error(ErrorCode::Io, dir + ": exists and is not a directory");
  fs::create_directories(dir, ec);
  if (ec) throw Error(ErrorCode::Io, dir + ": cannot create directory (" + ec.message() + ")");
  const std::string probe = (fs::path(dir) / ".uavision-write-test").string();
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f)
    throw Error(ErrorCode::Io, dir + ": directory is not writable (" + std::strerror(errno) + ")");
  std::fclose(f);
  std::remove(probe.c_str());
}

}  // namespace uav
