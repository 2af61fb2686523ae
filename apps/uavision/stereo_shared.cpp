// Helpers shared by the stereo-running subcommands: frame listing and the MAVLink obstacle fan.
#include "stereo_shared.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>

#include "arg_parsing.hpp"
#include "fan_orientation.hpp"
#include "frame_source.hpp"
#include "uav/error.hpp"

namespace uav::cli {

void StereoFlags::add_to(CLI::App* cmd) {
  cmd->add_option("--bands", bands, "distance bands in metres, ascending (default 2.0,4.5)");
  cmd->add_option("--uav-diameter", uav_diameter, "UAV diameter, metres (default 0.6)");
  cmd->add_option("--margin", margin, "safety margin, metres (default 0.2)");
  cmd->add_option("--min-area", min_area, "smallest obstacle, m^2 (default 0.08)");
  cmd->add_option("--min-range", min_range,
                  "nearest distance to measure, metres: the disparity range follows the rig "
                  "(default 0.5)");
  cmd->add_option("--num-disparities", num_disparities,
                  "disparity range (default: from the rig and --min-range)");
  cmd->add_option("--matcher", matcher,
                  "disparity matcher: sgm (default: semi-global, census, dense on weak texture), "
                  "sad (block matching, the fastest), sift, or hybrid (SAD + a plane per "
                  "low-texture segment from its row runs matched between the views and SIFT "
                  "points)");
  cmd->add_option("--sgm-paths", sgm_paths, "sgm: aggregation paths, 4 or 8 (default 4)");
  cmd->add_option("--input-bits", input_bits,
                  "bit depth of 16-bit frames, 8..16 (default: the PNG's sBIT chunk, else the "
                  "highest set bit of the pair)");
  cmd->add_option("--sgm-p1", sgm_p1, "sgm: penalty of a 1 px disparity step (default 10)");
  cmd->add_option("--sgm-p2", sgm_p2, "sgm: penalty of a larger step (default 120)");
  cmd->add_flag("--hybrid-no-sift", hybrid_no_sift,
                "hybrid: skip SIFT (no measurable gain on rendered scenes, most of its time)");
  cmd->add_option("--block-size", block_size, "sad/hybrid: block size, odd (default 9)");
  cmd->add_option("--prefilter-cap", prefilter_cap,
                  "sad/hybrid: x-Sobel prefilter cap N or off (default 31)");
  cmd->add_option("--texture-threshold", texture_threshold,
                  "sad/hybrid: minimum window texture (default 10)");
  cmd->add_option("--uniqueness", uniqueness,
                  "uniqueness ratio, percent (default 15 for sad, 5 for sgm)");
  cmd->add_option("--lr-check", lr_check,
                  "left-right check max difference PX or off (default 1 for sad, 3 for sgm)");
  cmd->add_option("--speckle-px", speckle,
                  "drop disparity patches smaller than N px: N, auto (W*H/8000) or off (default)");
  cmd->add_flag("--keep-ground", keep_ground, "do not remove the ground plane");
}

StereoParams StereoFlags::params() const {
  auto usage = [](const std::string& what) { throw Error(ErrorCode::InvalidArgument, what); };
  StereoParams p;
  p.bands.distances_m = parse_double_list("--bands", bands);
  p.vehicle.diameter_m = uav_diameter;
  p.vehicle.margin_m = margin;
  p.bands.min_obstacle_area_m2 = min_area;
  p.ground.remove = !keep_ground;
  if (!(min_range > 0) || !std::isfinite(min_range))
    usage("--min-range: expected a positive distance in metres");
  p.matcher.min_range_m = min_range;
  if (input_bits != 0 && (input_bits < 8 || input_bits > 16))
    usage("--input-bits: expected 8..16, got " + std::to_string(input_bits));
  p.input_bits = input_bits;
  if (num_disparities < 0 || num_disparities > 256)
    usage("--num-disparities: expected 1..256 (num_disparities), got " +
          std::to_string(num_disparities));
  p.matcher.num_disparities = num_disparities;
  p.matcher.sad.block_size = block_size;
  p.matcher.sad.prefilter_cap = parse_int_or_off("--prefilter-cap", prefilter_cap, 0);
  p.matcher.sad.texture_threshold = texture_threshold;
  if (!lr_check.empty()) {
    const int lr = parse_int_or_off("--lr-check", lr_check, -1);
    p.matcher.sad.lr_max_diff = lr;
    p.matcher.sgm.lr_max_diff = lr;
  }
  if (uniqueness >= 0) {
    p.matcher.sad.uniqueness_ratio = uniqueness;
    p.matcher.sgm.uniqueness_ratio = uniqueness;
  }
  if (sgm_paths != 4 && sgm_paths != 8)
    usage("--sgm-paths: expected 4 or 8, got " + std::to_string(sgm_paths));
  p.matcher.sgm.paths = sgm_paths;
  if (sgm_p1 < 1 || sgm_p1 > 4000) usage("--sgm-p1: expected 1..4000");
  if (sgm_p2 < sgm_p1 || sgm_p2 > 4000) usage("--sgm-p2: expected --sgm-p1..4000");
  p.matcher.sgm.p1 = sgm_p1;
  p.matcher.sgm.p2 = sgm_p2;
  p.matcher.speckle_max_px = speckle == "auto" ? -1 : parse_int_or_off("--speckle-px", speckle, 0);
  if (p.matcher.speckle_max_px < -1) usage("--speckle-px: expected N >= 0, auto or off");
  if (matcher == "sgm")
    p.matcher.kind = StereoMatcher::Sgm;
  else if (matcher == "sad")
    p.matcher.kind = StereoMatcher::Sad;
  else if (matcher == "sift")
    p.matcher.kind = StereoMatcher::Sift;
  else if (matcher == "hybrid")
    p.matcher.kind = StereoMatcher::Hybrid;
  else
    usage("--matcher: expected sgm, sad, sift or hybrid, got '" + matcher + "'");
  p.matcher.hybrid.sift_points = !hybrid_no_sift;
  return p;
}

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

ObstacleDistance stereo_fan(const MavlinkOptions& options, const StereoObstacleDetector& det,
                            const StereoResult& r,
                            const std::optional<Eigen::Matrix3d>& camera_to_world,
                            const Eigen::Vector3d& down_world) {
  ObstacleDistanceParams p = options.params();
  if (camera_to_world) orient_fan(p, *camera_to_world, *camera_to_world, down_world);
  return obstacle_distance_from_stereo(r, det.rig(), det.params(), p);
}

double wall_clock_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

double capture_seconds(const std::filesystem::path& file) {
  return name_seconds(file).value_or(wall_clock_s());
}

void publish_fan(MavlinkOutput* out, ObstacleDistance od, double capture_s) {
  if (!out) return;
  od.time_usec = to_usec(capture_s);
  out->publish(od, wall_clock_s());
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
