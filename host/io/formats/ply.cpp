// PLY point cloud writer (binary little-endian or ascii), MeshLab/CloudCompare compatible.
#include <cmath>
#include <cstring>
#include <sstream>

#include "uav/error.hpp"
#include "uav/formats.hpp"
#include "uav/image_io.hpp"

namespace uav {

namespace {

void append_le(std::string& out, const void* p, std::size_t n) {
  // All supported hosts (x86-64, AArch64) are little-endian; PLY binary is written as such.
  out.append(static_cast<const char*>(p), n);
}

}  // namespace

void write_ply(const std::string& path, const std::vector<cv::Point3f>& xyz,
               const std::vector<cv::Vec3b>& bgr, bool binary) {
  if (!bgr.empty() && bgr.size() != xyz.size())
    throw Error(ErrorCode::InvalidArgument, path + ": write_ply: " + std::to_string(bgr.size()) +
                                                " colours for " + std::to_string(xyz.size()) +
                                                " points");
  const bool color = !bgr.empty();
  std::ostringstream h;
  h << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n"
    << "comment written by uavision\n"
    << "element vertex " << xyz.size() << "\n"
    << "property float x\nproperty float y\nproperty float z\n";
  if (color) h << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  h << "end_header\n";
  std::string out = h.str();
  if (binary) {
    out.reserve(out.size() + xyz.size() * (color ? 15 : 12));
    for (std::size_t i = 0; i < xyz.size(); ++i) {
      const float v[3] = {xyz[i].x, xyz[i].y, xyz[i].z};
      append_le(out, v, sizeof(v));
      if (color) {
        const unsigned char c[3] = {bgr[i][2], bgr[i][1], bgr[i][0]};
        append_le(out, c, 3);
      }
    }
  } else {
    std::ostringstream body;
    body.precision(9);
    for (std::size_t i = 0; i < xyz.size(); ++i) {
      body << xyz[i].x << " " << xyz[i].y << " " << xyz[i].z;
      if (color) body << " " << int(bgr[i][2]) << " " << int(bgr[i][1]) << " " << int(bgr[i][0]);
      body << "\n";
    }
    out += body.str();
  }
  write_file(path, out);
}

std::size_t write_ply_image(const std::string& path, const cv::Mat& xyz, const cv::Mat& color,
                            const cv::Mat& mask, bool binary) {
  if (xyz.type() != CV_32FC3)
    throw Error(ErrorCode::InvalidArgument, path + ": write_ply_image: xyz must be CV_32FC3");
  if (!color.empty() &&
      (color.size() != xyz.size() || (color.type() != CV_8UC1 && color.type() != CV_8UC3)))
    throw Error(ErrorCode::InvalidArgument,
                path + ": write_ply_image: color must be CV_8UC1 or CV_8UC3 of the xyz size");
  if (!mask.empty() && (mask.size() != xyz.size() || mask.type() != CV_8UC1))
    throw Error(ErrorCode::InvalidArgument,
                path + ": write_ply_image: mask must be CV_8UC1 of the xyz size");
  std::vector<cv::Point3f> pts;
  std::vector<cv::Vec3b> cols;
  for (int y = 0; y < xyz.rows; ++y) {
    const cv::Vec3f* p = xyz.ptr<cv::Vec3f>(y);
    for (int x = 0; x < xyz.cols; ++x) {
      const cv::Vec3f v = p[x];
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) || !(v[2] > 0))
        continue;
      if (!mask.empty() && mask.at<uchar>(y, x) == 0) continue;
      pts.emplace_back(v[0], v[1], v[2]);
      if (color.type() == CV_8UC3) {
        cols.push_back(color.at<cv::Vec3b>(y, x));
      } else if (!color.empty()) {
        const uchar g = color.at<uchar>(y, x);
        cols.emplace_back(g, g, g);
      }
    }
  }
  write_ply(path, pts, cols, binary);
  return pts.size();
}

}  // namespace uav
