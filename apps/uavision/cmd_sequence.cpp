// uavision sequence: the stereo or monocular pipeline over a posed recording (image
// directories, a video or a camera), fused into a GlobalMap with a path planned to --goal every
// frame (frames.jsonl, summary.json, map.png/.ply/.bt, path.json); --realtime feeds the frames
// at the camera rate through a latest-wins queue.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "arg_parsing.hpp"
#include "commands.hpp"
#include "frame_stats.hpp"
#include "map_outputs.hpp"
#include "realtime_feed.hpp"
#include "sequence_inputs.hpp"
#include "sequence_pipeline.hpp"
#include "stereo_shared.hpp"
#include "uav/error.hpp"
#include "uav/global_map.hpp"
#include "uav/ground_height.hpp"
#include "uav/image_io.hpp"
#include "uav/next_waypoint.hpp"
#include "uav/planner.hpp"
#include "uav/stereo_detector.hpp"

namespace uav::cli {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

json vec3(const cv::Vec3d& v) {
  return {v[0], v[1], v[2]};
}

json pose_json(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.rotation());
  const Eigen::Vector3d p = T.translation();
  return {{"position_m", {p.x(), p.y(), p.z()}}, {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// Frames per second over the frames ending at `ends[i0 .. i1)` (seconds since the start).
json window_fps(const std::vector<double>& ends, std::size_t i0, std::size_t i1) {
  if (i1 <= i0 + 1) return nullptr;
  return double(i1 - i0 - 1) / std::max(ends[i1 - 1] - ends[i0], 1e-9);
}

json no_goal_path() {
  return {{"found", false}, {"reason", "no --goal given"}, {"waypoints", json::array()}};
}

/// The frames to process: straight from the source, or through the realtime feed.
class FrameFeed {
 public:
  FrameFeed(FrameSource& source, const SequenceArgs& a) : source_(source), max_(a.max_frames) {
    if (a.realtime_fps > 0)
      feed_ = std::make_unique<RealtimeFeed>(source, a.realtime_fps, std::size_t(a.queue),
                                             std::size_t(a.max_frames));
  }
  bool next(ArrivedFrame& f) {
    if (feed_) return feed_->pop(f);
    if (max_ > 0 && read_ >= std::size_t(max_)) return false;
    if (!source_.next(f.frame)) return false;
    f.arrival = Clock::now();
    ++read_;
    return true;
  }
  std::size_t arrived() const { return feed_ ? feed_->arrived() : read_; }
  std::size_t dropped() const { return feed_ ? feed_->dropped() : 0; }

 private:
  FrameSource& source_;
  int max_;
  std::size_t read_ = 0;
  std::unique_ptr<RealtimeFeed> feed_;
};

int run(const SequenceArgs& a) {
  const SequenceInputs in = read_sequence_inputs(a);
  const StereoParams sp = a.tuning.params();
  auto rt = a.flags.make_runtime();
  auto mav = make_mavlink_output(a.mavlink);
  MonoSequenceParams mp;
  mp.min_baseline_m = a.min_baseline;
  mp.up_world = in.up;
  std::unique_ptr<SequencePipeline> pipeline =
      in.mono ? make_mono_pipeline(*rt, a.calib, mp)
              : make_stereo_pipeline(*rt, a.calib, a.calib_right, sp, mav ? &a.mavlink : nullptr,
                                     in.up);
  const PlannerParams pp = a.map.planner_params(sp.vehicle.diameter_m, sp.vehicle.margin_m);
  PathPlanner planner(pp);

  ensure_output_dir(a.out);
  const std::string tmp = a.out + "/.frames.jsonl.tmp";
  std::ofstream lines(tmp);
  if (!lines) throw Error(ErrorCode::Io, tmp + ": cannot create");

  FlightMap flight(a.map, in.up);  // ground: the median of the recent frames' ground planes
  GlobalMap* map = nullptr;
  std::vector<cv::Vec3d> track;
  std::vector<double> frame_ends;  // seconds since t0 at which each processed frame ended
  PlanResult last_plan;
  FrameStats stats, end_to_end;
  std::size_t processed = 0, skipped = 0;
  int input_bits = 0;  // the bit depth of the first processed frame
  const auto t0 = Clock::now();
  FrameFeed feed(*in.source, a);
  ArrivedFrame af;
  while (feed.next(af)) {
    const SourceFrame& f = af.frame;
    double stamp = 0;
    const std::optional<Eigen::Isometry3d> sensor_to_world = frame_pose(a, in, f, stamp);
    if (!sensor_to_world) {
      ++skipped;
      continue;
    }
    const auto tf = Clock::now();
    const FrameResult fr = pipeline->process(f, *sensor_to_world, stats);
    // Stamped with the capture time: the recording's (the trajectory's time base), or the wall
    // clock for a live camera.
    if (fr.fan) publish_fan(mav.get(), *fr.fan, f.live ? wall_clock_s() : stamp);
    const Eigen::Vector3d c = fr.camera_to_world.translation();
    const cv::Vec3d start(c.x(), c.y(), c.z());

    auto tm = Clock::now();
    flight.observe_ground(start, fr.ground_below_m,
                          fr.depth_noise ? stereo_map_params(fr.depth_noise->disparity_sigma_px,
                                                             fr.depth_noise->focal_baseline_px_m,
                                                             fr.depth_noise->point_spacing_rad)
                                         : GlobalMapParams{});
    map = flight.map();
    if (map) {
      map->integrate(fr.points, fr.camera_to_world, stamp);
      map->clear_footprint(start, pp.uav_radius_m, stamp);  // the vehicle's own space is free
    }
    stats.add("map", ms_since(tm));

    tm = Clock::now();
    json plan{{"found", false}, {"next_waypoint", nullptr}, {"status", nullptr}};
    if (!in.goal) {
      plan["reason"] = "no --goal given";
    } else if (!map) {
      plan["reason"] = "no map yet (no frame has measured the ground)";
    } else {
      last_plan = planner.plan(*map, start, *in.goal);
      plan["found"] = last_plan.found;
      if (!last_plan.found) {
        plan["reason"] = last_plan.reason;
      } else if (fr.free) {
        const NextWaypoint nw = next_waypoint(last_plan.waypoints, fr.camera_to_world,
                                              pipeline->camera_matrix(), *fr.free);
        plan["next_waypoint"] = vec3(nw.waypoint_world);
        plan["status"] = to_string(nw.status);
      } else {
        // No free regions from this pipeline: the path's carrot, unchecked by the frame.
        const FreeImageRegion anywhere{cv::Rect2d(0, 0, f.left.cols, f.left.rows),
                                       cv::Point2d(0.5 * f.left.cols, 0.5 * f.left.rows), 1e9};
        const NextWaypoint nw = next_waypoint(last_plan.waypoints, fr.camera_to_world,
                                              pipeline->camera_matrix(), {anywhere});
        plan["next_waypoint"] = vec3(nw.carrot_world);
        plan["status"] = "map_only";
      }
      if (last_plan.found) plan["length_m"] = last_plan.length_m;
    }
    stats.add("plan", ms_since(tm));
    const double e2e = ms_since(af.arrival);
    end_to_end.add("end_to_end", e2e);
    track.push_back(start);

    json j = fr.record;
    j["frame"] = f.index;
    j[in.mono ? "image" : "left"] = f.name;
    j["timestamp"] = stamp;
    j["input_bits"] = f.bits;
    if (processed == 0) input_bits = f.bits;
    j["pose"] = pose_json(fr.camera_to_world);
    j["plan"] = plan;
    j["map"] = {{"occupied_cells", map ? map->occupied_cells() : 0},
                {"known_cells", map ? map->known_cells() : 0},
                {"occupied_voxels", map ? map->occupied_voxels().size() : 0},
                {"ground_height_m", map ? json(map->params().ground_height_m) : json(nullptr)}};
    j["end_to_end_ms"] = e2e;
    lines << j.dump() << "\n";
    stats.add("frame", ms_since(tf));
    frame_ends.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    ++processed;
    const std::size_t n = in.source->size();
    progress_line("frame " + std::to_string(f.index + 1) +
                  (n > 0 ? "/" + std::to_string(n) : std::string()));
  }
  progress_line("");
  lines.close();
  const std::size_t arrived = feed.arrived(), dropped = feed.dropped();
  if (processed == 0 || !map) {
    fs::remove(tmp);
    throw Error(ErrorCode::Io,
                processed == 0
                    ? "--poses " + a.poses + ": no frame of " + in.source_name +
                          " lies within the trajectory"
                    : "sequence: no frame measured the ground, so there is no map (" +
                          std::to_string(processed) + " frames; mono needs camera motion)");
  }
  if (!lines) throw Error(ErrorCode::Io, tmp + ": write failed");
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();

  write_map_files(a.out, *map, track, last_plan);
  write_file(a.out + "/path.json",
             in.goal ? path_json(last_plan) + "\n" : no_goal_path().dump(2) + "\n");
  fs::rename(tmp, a.out + "/frames.jsonl");
  const std::size_t tenth = std::max<std::size_t>(2, frame_ends.size() / 10);
  json latency = stats.to_json();
  latency.update(end_to_end.to_json());
  json s{{"camera", in.mono ? "mono" : "stereo"},
         {"source", in.source_name},
         {"frames", arrived},
         {"processed", processed},
         {"skipped_outside_trajectory", skipped},
         {"frames_dropped", dropped},
         {"wall_s", wall},
         {"fps", processed / std::max(wall, 1e-9)},
         {"fps_first_10pct", window_fps(frame_ends, 0, std::min(tenth, frame_ends.size()))},
         {"fps_last_10pct",
          window_fps(frame_ends, frame_ends.size() - std::min(tenth, frame_ends.size()),
                     frame_ends.size())},
         {"latency_ms", latency},
         {"peak_rss_mb", peak_rss_mb()},
         {"backend", rt->describe()},
         {"input_bits", input_bits},
         {"poses_frame", in.body ? "body" : "camera"},
         {"pose_frame", in.mono ? "camera to world (x right, y down, z forward)"
                                : "rectified left camera to world (x right, y down, z forward)"},
         {"map",
          {{"cell_m", map->params().cell_m},
           {"occupied_cells", map->occupied_cells()},
           {"known_cells", map->known_cells()},
           {"occupied_voxels", map->occupied_voxels().size()},
           {"ground_height_m", map->params().ground_height_m},
           {"ground_frames", flight.ground().count()},
           {"max_sigma_depth_m",
            std::isfinite(map->max_sigma_depth()) ? json(map->max_sigma_depth()) : json(nullptr)},
           {"memory_bytes", map->memory_bytes()}}},
         {"path_found", in.goal ? json(last_plan.found) : json(nullptr)}};
  if (a.realtime_fps > 0)
    s["realtime"] = {{"fps", a.realtime_fps},
                     {"queue_capacity", a.queue},
                     {"frames_arrived", arrived},
                     {"frames_dropped", dropped},
                     {"end_to_end_ms", end_to_end.to_json()["end_to_end"]}};
  write_file(a.out + "/summary.json", s.dump(2) + "\n");
  std::cout << processed << "/" << arrived << " frames (" << skipped << " outside the trajectory, "
            << dropped << " dropped), " << s["fps"].get<double>() << " fps, "
            << map->occupied_cells() << " occupied cells, path "
            << (last_plan.found ? "found" : "not found") << "; wrote " << a.out
            << "/{frames.jsonl,summary.json,map.png,map.ply,map.bt,path.json}\n";
  return 0;
}

}  // namespace

void add_sequence(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "sequence",
      "Stereo or mono over a posed recording: global map, path to --goal, next waypoint");
  auto a = std::make_shared<SequenceArgs>();
  cmd->add_option("--camera", a->camera, "stereo | mono (default stereo)")
      ->check(CLI::IsMember({"stereo", "mono"}));
  cmd->add_option(
         "--calib", a->calib,
         "stereo: OpenCV YAML/XML (K1 D1 K2 D2 R T), EuRoC sensor.yaml (left), Kalibr "
         "camchain.yaml, or a rectified rig as YAML fields fx, cx, cy, baseline (metres); "
         "mono: intrinsics (OpenCV YAML K1 D1, YAML fields fx fy cx cy, or EuRoC sensor.yaml)")
      ->required();
  cmd->add_option("--calib-right", a->calib_right, "EuRoC sensor.yaml of the right camera");
  cmd->add_option("--left-dir", a->left_dir, "stereo: left frames (name order; names in ns)");
  cmd->add_option("--right-dir", a->right_dir, "stereo: right frames (name order)");
  cmd->add_option("--frames-dir", a->frames_dir, "mono: frames (name order; names in ns)");
  cmd->add_option("--video", a->video,
                  "video file (OpenCV videoio); stereo frames side by side (left half = left)");
  cmd->add_option("--camera-index", a->camera_index,
                  "camera device N (OpenCV videoio); stereo frames side by side");
  cmd->add_option("--time-offset", a->time_offset,
                  "video/camera: trajectory time of the first frame, seconds (default: the "
                  "trajectory's first time)");
  cmd->add_option("--poses", a->poses, "trajectory file (TUM, or EuRoC CSV)")->required();
  cmd->add_option("--poses-format", a->poses_format,
                  "tum | euroc (default: euroc for .csv, else tum)")
      ->check(CLI::IsMember({"tum", "euroc"}));
  cmd->add_option("--poses-frame", a->poses_frame,
                  "body | camera (default: body when --calib has T_BS)")
      ->check(CLI::IsMember({"body", "camera"}));
  cmd->add_flag("--poses-by-index", a->poses_by_index,
                "pose i for frame i (default: by the frame's time, interpolated)");
  cmd->add_option("--goal", a->goal, "goal X,Y,Z in the world frame, metres");
  cmd->add_option("--up", a->up, "world up vector X,Y,Z (default 0,0,1)");
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->add_option("--max-frames", a->max_frames, "use only the first N frames (0 = all)");
  cmd->add_option("--realtime", a->realtime_fps,
                  "feed frames at FPS through a bounded queue (latest frame wins)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--queue", a->queue, "--realtime queue capacity (default 1)")
      ->check(CLI::Range(1, 16));
  a->tuning.add_to(cmd);
  a->map.add_to(cmd);
  cmd->add_option("--min-baseline", a->min_baseline,
                  "mono: camera motion that makes a new pair with the key frame, metres "
                  "(default 0.05)")
      ->check(CLI::PositiveNumber);
  a->flags.add_to(cmd);
  add_mavlink_options(cmd, a->mavlink);
  cmd->callback([&action, a] {
    check_sequence_args(*a);  // at parse time: exit code 2
    action = [a] { return run(*a); };
  });
}

}  // namespace uav::cli
