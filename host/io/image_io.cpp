// Image reading (grey conversion) and atomic writes (temporary name, then rename).
#include "uav/image_io.hpp"

#include <cerrno>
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

cv::Mat read_image_gray(const std::string& path) {
  cv::Mat m = read_image_raw(path);
  if (m.depth() == CV_16U) {
    m.convertTo(m, CV_8U, 1.0 / 256.0);
  } else if (m.depth() == CV_32F || m.depth() == CV_64F) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(m.reshape(1), &lo, &hi);
    m.convertTo(m, CV_8U, hi > lo ? 255.0 / (hi - lo) : 1.0, hi > lo ? -lo * 255.0 / (hi - lo) : 0);
  } else if (m.depth() != CV_8U) {
    m.convertTo(m, CV_8U);
  }
  if (m.channels() == 3) cv::cvtColor(m, m, cv::COLOR_BGR2GRAY);
  if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2GRAY);
  if (m.channels() != 1)
    throw Error(ErrorCode::Io,
                path + ": unsupported channel count " + std::to_string(m.channels()));
  return m;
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
