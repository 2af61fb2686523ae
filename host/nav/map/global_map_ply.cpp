// GlobalMap::write_ply: cell tops as a binary PLY point cloud coloured by height.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "uav/global_map.hpp"
#include "uav/image_io.hpp"

namespace uav {

namespace {

template <typename T>
void append(std::string& out, T v) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));
  out.append(bytes, sizeof(T));
}

}  // namespace

void GlobalMap::write_ply(const std::string& path) const {
  std::string body;
  int count = 0;
  const double range = params_.hist_max_m - params_.hist_min_m;
  for (int r = 0; r < n_; ++r) {
    for (int c = 0; c < n_; ++c) {
      const cv::Point cell(i0_ + c, j0_ + r);
      const double h = robust_height(cell);
      if (std::isnan(h)) continue;
      const cv::Vec3d w = to_world(cell_center(cell), h);
      const double x = std::clamp((h - params_.hist_min_m) / range, 0.0, 1.0);
      append(body, static_cast<float>(w[0]));
      append(body, static_cast<float>(w[1]));
      append(body, static_cast<float>(w[2]));
      append(body, static_cast<std::uint8_t>(255 * x));
      append(body, static_cast<std::uint8_t>(255 * (1 - std::abs(2 * x - 1))));
      append(body, static_cast<std::uint8_t>(255 * (1 - x)));
      ++count;
    }
  }
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment uavision GlobalMap cell tops, world "
      "frame, metres\nelement vertex " +
      std::to_string(count) +
      "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty "
      "uchar green\nproperty uchar blue\nend_header\n";
  write_file(path, header + body);
}

}  // namespace uav
