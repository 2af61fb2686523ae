// PFM (portable float map) reading and writing, Middlebury convention: bottom row first.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "uav/error.hpp"
#include "uav/formats.hpp"
#include "uav/image_io.hpp"

namespace uav {

namespace {

bool host_little_endian() {
  const std::uint16_t one = 1;
  unsigned char b = 0;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

std::string read_bytes(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(ErrorCode::Io, path + ": no such file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(ErrorCode::Io, path + ": cannot open");
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Next whitespace-separated header token starting at `pos`; pos ends after it.
std::string header_token(const std::string& s, std::size_t& pos) {
  while (pos < s.size() && std::isspace(static_cast<unsigned char>(s[pos]))) ++pos;
  const std::size_t start = pos;
  while (pos < s.size() && !std::isspace(static_cast<unsigned char>(s[pos])) && pos - start < 32)
    ++pos;
  return s.substr(start, pos - start);
}

}  // namespace

void write_pfm(const std::string& path, const cv::Mat& image) {
  if (image.empty() || image.channels() != 1)
    throw Error(ErrorCode::InvalidArgument,
                path + ": write_pfm: image must be a non-empty one-channel image");
  cv::Mat f;
  image.convertTo(f, CV_32F);
  std::ostringstream header;
  header << "Pf\n" << f.cols << " " << f.rows << "\n-1\n";
  std::string bytes = header.str();
  const std::size_t row_bytes = std::size_t(f.cols) * sizeof(float);
  const std::size_t offset = bytes.size();
  bytes.resize(offset + row_bytes * f.rows);
  const bool swap = !host_little_endian();
  for (int y = 0; y < f.rows; ++y) {
    char* dst = &bytes[offset + row_bytes * std::size_t(f.rows - 1 - y)];
    std::memcpy(dst, f.ptr<float>(y), row_bytes);
    if (swap)
      for (std::size_t i = 0; i < row_bytes; i += 4) {
        std::swap(dst[i], dst[i + 3]);
        std::swap(dst[i + 1], dst[i + 2]);
      }
  }
  write_file(path, bytes);
}

cv::Mat read_pfm(const std::string& path) {
  const std::string s = read_bytes(path);
  std::size_t pos = 0;
  const std::string magic = header_token(s, pos);
  if (magic == "PF")
    throw Error(ErrorCode::Io,
                path + ": colour PFM (PF) is not supported; expected Pf (one channel)");
  if (magic != "Pf") throw Error(ErrorCode::Io, path + ": not a PFM file (no 'Pf' header)");
  const std::string ws = header_token(s, pos), hs = header_token(s, pos), ss = header_token(s, pos);
  char* end = nullptr;
  const long w = std::strtol(ws.c_str(), &end, 10);
  const bool w_ok = !ws.empty() && *end == 0;
  const long h = std::strtol(hs.c_str(), &end, 10);
  const bool h_ok = !hs.empty() && *end == 0;
  const double scale = std::strtod(ss.c_str(), &end);
  const bool s_ok = !ss.empty() && *end == 0;
  if (!w_ok || !h_ok || w < 1 || h < 1 || w > 65535 || h > 65535)
    throw Error(ErrorCode::Io, path + ": PFM header: bad size '" + ws + " " + hs + "'");
  if (!s_ok || scale == 0 || !std::isfinite(scale))
    throw Error(ErrorCode::Io, path + ": PFM header: bad scale '" + ss + "'");
  if (pos >= s.size() || !std::isspace(static_cast<unsigned char>(s[pos])))
    throw Error(ErrorCode::Io, path + ": PFM header: missing newline after the scale");
  ++pos;  // exactly one whitespace byte ends the header
  const std::size_t row_bytes = std::size_t(w) * sizeof(float);
  const std::size_t need = row_bytes * std::size_t(h);
  if (s.size() - pos < need)
    throw Error(ErrorCode::Io, path + ": PFM data truncated: " + std::to_string(s.size() - pos) +
                                   " bytes for " + std::to_string(w) + "x" + std::to_string(h) +
                                   " floats (" + std::to_string(need) + " needed)");
  const bool swap = (scale < 0) != host_little_endian();
  cv::Mat m(int(h), int(w), CV_32FC1);
  for (int y = 0; y < m.rows; ++y) {
    char* dst = reinterpret_cast<char*>(m.ptr<float>(y));
    std::memcpy(dst, &s[pos + row_bytes * std::size_t(m.rows - 1 - y)], row_bytes);
    if (swap)
      for (std::size_t i = 0; i < row_bytes; i += 4) {
        std::swap(dst[i], dst[i + 3]);
        std::swap(dst[i + 1], dst[i + 2]);
      }
  }
  return m;
}

}  // namespace uav
