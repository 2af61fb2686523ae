// GlobalMap::write_octomap_bt: the map as an OctoMap binary tree (.bt) for octovis and ROS tools.
#include <octomap/OcTree.h>

#include <cmath>
#include <sstream>

#include "uav/error.hpp"
#include "uav/global_map.hpp"
#include "uav/image_io.hpp"

namespace uav {

std::vector<cv::Vec3d> GlobalMap::occupied_voxels() const {
  std::vector<cv::Vec3d> out;
  const double res = params_.cell_m;
  const double band_lo = params_.flight_band_min_m, band_hi = params_.flight_band_max_m;
  for (int r = 0; r < n_; ++r) {
    for (int c = 0; c < n_; ++c) {
      const cv::Point cell(i0_ + c, j0_ + r);
      const cv::Vec2d span = height_span(cell);
      if (std::isnan(span[0])) continue;
      const bool keep_band = occupied(cell);
      const cv::Vec2d centre = cell_center(cell);
      for (double h = span[0] + 0.5 * res; h < span[1]; h += res) {
        if (!keep_band && h >= band_lo && h <= band_hi) continue;
        out.push_back(to_world(centre, h));
      }
    }
  }
  return out;
}

void GlobalMap::write_octomap_bt(const std::string& path) const {
  octomap::OcTree tree(params_.cell_m);
  for (const cv::Vec3d& w : occupied_voxels())
    tree.updateNode(octomap::point3d(static_cast<float>(w[0]), static_cast<float>(w[1]),
                                     static_cast<float>(w[2])),
                    true, true);
  tree.updateInnerOccupancy();
  std::ostringstream bytes;
  if (!tree.writeBinary(bytes))
    throw Error(ErrorCode::Io, path + ": OctoMap could not serialise the tree");
  write_file(path, bytes.str());
}

}  // namespace uav
