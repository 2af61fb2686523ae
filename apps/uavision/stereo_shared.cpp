// Helpers shared by the stereo-running subcommands: frame listing and the MAVLink obstacle fan.
#include "stereo_shared.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>

#include "uav/error.hpp"

namespace uav::cli {

namespace fs = std::filesystem;

std::vector<fs::path> image_files(const std::string& dir, const char* flag) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(ErrorCode::Io, std::string(flag) + " " + dir + ": not a directory");
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".pgm" || ext == ".ppm" ||
                                ext == ".bmp" || ext == ".tif" || ext == ".tiff"))
      out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) throw Error(ErrorCode::Io, std::string(flag) + " " + dir + ": no images");
  return out;
}

void publish_stereo_fan(MavlinkOutput* out, const MavlinkOptions& options,
                        const StereoObstacleDetector& det, const StereoResult& r) {
  if (!out) return;
  ObstacleDistance od = obstacle_distance_from_stereo(r, det.rig(), det.params(), options.params());
  const double now =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  od.time_usec = std::uint64_t(now * 1e6);
  out->publish(od, now);
}

void add_stereo_timing(FrameStats& stats, const StereoTiming& t) {
  stats.add("rectify", t.rectify);
  stats.add("disparity", t.disparity);
  stats.add("ground", t.ground);
  stats.add("obstacles", t.obstacles);
  stats.add("feasible", t.feasible);
  stats.add("reconstruct", t.reconstruct);
  stats.add("total", t.total);
}

}  // namespace uav::cli
