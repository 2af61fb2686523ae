// write_map_files and peak_rss_mb, shared by `sequence` and `fly`.
#include "map_outputs.hpp"

#include <sys/resource.h>

#include "uav/image_io.hpp"

namespace uav::cli {

void write_map_files(const std::string& dir, const GlobalMap& map,
                     const std::vector<cv::Vec3d>& track, const PlanResult& last_plan) {
  GlobalMap::PngOptions po;
  po.track_world = track;
  if (last_plan.found) po.path_world = last_plan.waypoints;
  write_image(dir + "/map.png", map.to_png(po));
  map.write_ply(dir + "/map.ply");
  map.write_octomap_bt(dir + "/map.bt");
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

}  // namespace uav::cli
