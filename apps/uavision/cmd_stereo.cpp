// uavision stereo: the stereo obstacle pipeline on one pair, a ready disparity or depth image,
// or a whole recording (--left-dir / --right-dir: frames.jsonl + summary.json).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "arg_parsing.hpp"
#include "commands.hpp"
#include "frame_stats.hpp"
#include "mavlink_options.hpp"
#include "stereo_shared.hpp"
#include "uav/error.hpp"
#include "uav/formats.hpp"
#include "uav/image_io.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/stereo_output.hpp"

namespace uav::cli {

namespace fs = std::filesystem;

namespace {

struct StereoArgs {
  std::string calib, calib_right, left, right, left_dir, right_dir, disparity_in, depth_in, out;
  StereoFlags tuning;
  bool save_images = false;
  BackendFlags flags;
  MavlinkOptions mavlink;
};

[[noreturn]] void usage(const std::string& what) {
  throw Error(ErrorCode::InvalidArgument, what);
}

void print_summary(const StereoResult& r) {
  for (const auto& b : r.bands) {
    std::cout << "band < " << b.max_distance_m << " m: " << b.obstacles.size() << " obstacle(s)";
    if (b.blocked)
      std::cout << ", BLOCKED";
    else if (b.steer_deg)
      std::cout << ", steer az " << (*b.steer_deg)[0] << " el " << (*b.steer_deg)[1] << " deg";
    std::cout << "\n";
    for (const auto& o : b.obstacles)
      std::cout << "  #" << o.id << " box [" << o.bbox_px.x << "," << o.bbox_px.y << ","
                << o.bbox_px.width << "," << o.bbox_px.height << "] median " << o.median_distance_m
                << " m, size " << o.size_m[0] << " x " << o.size_m[1] << " m\n";
  }
  std::cout << "total " << r.timing.total << " ms on " << r.backend << "\n";
}

int run_sequence(const StereoArgs& a, StereoObstacleDetector& det, const StereoParams& p,
                 const std::string& backend, MavlinkOutput* mav) {
  auto lefts = image_files(a.left_dir, "--left-dir");
  auto rights = image_files(a.right_dir, "--right-dir");
  if (lefts.size() != rights.size())
    usage("--left-dir has " + std::to_string(lefts.size()) + " images but --right-dir has " +
          std::to_string(rights.size()));
  const std::string tmp = a.out + "/.frames.jsonl.tmp";
  std::ofstream lines(tmp);
  if (!lines) throw Error(ErrorCode::Io, tmp + ": cannot create");
  FrameStats stats;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < lefts.size(); ++i) {
    cv::Mat l, rr;
    read_pair_gray(lefts[i].string(), rights[i].string(), p.input_bits, l, rr);
    StereoResult r = det.detect(l, rr);
    auto j = nlohmann::json::parse(stereo_result_json(r, p, -1));
    j["frame"] = i;
    j["left"] = lefts[i].filename().string();
    lines << j.dump() << "\n";
    if (mav) publish_fan(mav, stereo_fan(a.mavlink, det, r), capture_seconds(lefts[i]));
    add_stereo_timing(stats, r.timing);
    if (a.save_images) {
      const std::string d = a.out + "/frames/" + lefts[i].stem().string();
      fs::create_directories(d);
      write_stereo_outputs(d, r, p);
    }
    progress_line("frame " + std::to_string(i + 1) + "/" + std::to_string(lefts.size()));
  }
  progress_line("");
  lines.close();
  if (!lines) throw Error(ErrorCode::Io, tmp + ": write failed");
  fs::rename(tmp, a.out + "/frames.jsonl");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json s{{"frames", lefts.size()},
                   {"wall_s", wall},
                   {"fps", lefts.size() / std::max(wall, 1e-9)},
                   {"latency_ms", stats.to_json()},
                   {"backend", backend}};
  write_file(a.out + "/summary.json", s.dump(2) + "\n");
  std::cout << lefts.size() << " frames, " << s["fps"].get<double>() << " fps; wrote " << a.out
            << "/frames.jsonl and summary.json\n";
  return 0;
}

// What the options alone decide: one input, and parameter values. Run while the command
// line is parsed (exit code 2); what needs the calibration or the images is checked later.
void check_args(const StereoArgs& a) {
  const int inputs = int(!a.left.empty() || !a.right.empty()) + int(!a.left_dir.empty()) +
                     int(!a.disparity_in.empty()) + int(!a.depth_in.empty());
  if (inputs != 1)
    usage(
        "give exactly one input: --left/--right, --left-dir/--right-dir, --disparity-in or "
        "--depth-in");
  if (!a.left.empty() != !a.right.empty()) usage("--left and --right go together");
  if (!a.left_dir.empty() != !a.right_dir.empty()) usage("--left-dir and --right-dir go together");
  const StereoParams p = a.tuning.params();
  for (std::size_t i = 0; i < p.bands.distances_m.size(); ++i) {
    if (!(p.bands.distances_m[i] > 0))
      usage("--bands: " + std::to_string(p.bands.distances_m[i]) + " m is not a positive distance");
    if (i && p.bands.distances_m[i] <= p.bands.distances_m[i - 1])
      usage("--bands: distances must be ascending");
  }
  if (!(p.vehicle.diameter_m > 0) || !std::isfinite(p.vehicle.diameter_m))
    usage("--uav-diameter: must be a positive number of metres");
  if (!(p.vehicle.margin_m >= 0) || !std::isfinite(p.vehicle.margin_m))
    usage("--margin: must be >= 0 metres");
  if (!(p.bands.min_obstacle_area_m2 >= 0)) usage("--min-area: must be >= 0 m^2");
  if (p.matcher.sad.block_size < 3 || p.matcher.sad.block_size > 31 ||
      p.matcher.sad.block_size % 2 == 0)
    usage("--block-size: expected an odd integer in 3..31, got " +
          std::to_string(p.matcher.sad.block_size));
}

int run(const StereoArgs& a) {
  StereoParams p = a.tuning.params();
  // The first input image gives the image size where the calibration has none.
  const std::string first = !a.left.empty() ? a.left
                            : !a.left_dir.empty()
                                ? image_files(a.left_dir, "--left-dir").front().string()
                            : !a.disparity_in.empty() ? a.disparity_in
                                                      : a.depth_in;
  const cv::Mat first_image = first == a.depth_in ? read_depth_image(first) : read_image_raw(first);
  const StereoCalibration calib =
      with_image_size(read_stereo_calibration(a.calib, a.calib_right), first_image.size(), first);
  auto rt = a.flags.make_runtime();
  StereoObstacleDetector det(*rt, calib, p);
  ensure_output_dir(a.out);
  auto mav = make_mavlink_output(a.mavlink);
  if (!a.left_dir.empty()) return run_sequence(a, det, p, rt->describe(), mav.get());

  StereoResult r;
  if (!a.left.empty()) {
    cv::Mat l, rr;
    read_pair_gray(a.left, a.right, p.input_bits, l, rr);
    det.detect(l, rr);  // warm-up: OpenCL programs are built once, outside the frame time
    r = det.detect(l, rr);
  } else if (!a.disparity_in.empty()) {
    r = det.detect_from_disparity(read_image_raw(a.disparity_in));
  } else {
    r = det.detect_from_depth(read_depth_image(a.depth_in));
  }
  if (mav) publish_fan(mav.get(), stereo_fan(a.mavlink, det, r), capture_seconds(first));
  write_stereo_outputs(a.out, r, p);
  print_summary(r);
  std::cout << "wrote " << a.out << "/{result.json,overlay.png,disparity_color.png,grid.png,...}\n";
  return 0;
}

}  // namespace

void add_stereo(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("stereo", "Stereo obstacle detection (DJI Guidance method)");
  auto a = std::make_shared<StereoArgs>();
  cmd->add_option(
         "--calib", a->calib,
         "calibration file: OpenCV YAML/XML (K1 D1 K2 D2 R T), EuRoC sensor.yaml (left), Kalibr "
         "camchain.yaml, or a rectified rig as YAML fields fx, cx, cy, baseline (metres)")
      ->required();
  cmd->add_option("--calib-right", a->calib_right, "EuRoC sensor.yaml of the right camera");
  cmd->add_option("--left", a->left, "left image");
  cmd->add_option("--right", a->right, "right image");
  cmd->add_option("--left-dir", a->left_dir, "directory of left frames (name order)");
  cmd->add_option("--right-dir", a->right_dir, "directory of right frames (name order)");
  cmd->add_option("--disparity-in", a->disparity_in,
                  "ready disparity (16-bit PNG x16) of the rectified left view");
  cmd->add_option("--depth-in", a->depth_in,
                  "ready depth (PFM metres or 16-bit PNG mm) of the rectified left view");
  cmd->add_option("--out", a->out, "output directory")->required();
  a->tuning.add_to(cmd);
  cmd->add_flag("--save-images", a->save_images, "sequence: write every frame's pictures too");
  a->flags.add_to(cmd);
  add_mavlink_options(cmd, a->mavlink);
  cmd->callback([&action, a] {
    check_args(*a);
    action = [a] { return run(*a); };
  });
}

}  // namespace uav::cli
