// uavision sequence: the stereo pipeline over a posed recording, fused into a GlobalMap with a
// path planned to --goal every frame (frames.jsonl, summary.json, map.png/.ply/.bt, path.json).
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "arg_parsing.hpp"
#include "commands.hpp"
#include "frame_stats.hpp"
#include "mavlink_options.hpp"
#include "stereo_shared.hpp"
#include "uav/error.hpp"
#include "uav/global_map.hpp"
#include "uav/image_io.hpp"
#include "uav/next_waypoint.hpp"
#include "uav/planner.hpp"
#include "uav/poses.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/stereo_output.hpp"

namespace uav::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// Frames this close outside the trajectory's span (seconds) take its end pose: the text
/// timestamps of a TUM file and the nanosecond file names may round apart by an ulp.
constexpr double kSpanToleranceS = 1e-6;

struct SequenceArgs {
  std::string calib, calib_right, left_dir, right_dir, poses, poses_format, poses_frame, goal, out;
  std::string up = "0,0,1";
  bool poses_by_index = false;
  int max_frames = 0;
  BackendFlags flags;
  MavlinkOptions mavlink;
};

[[noreturn]] void usage(const std::string& what) {
  throw Error(ErrorCode::InvalidArgument, what);
}

/// Seconds of an ASL frame name (nanoseconds), computed as the EuRoC reader does.
std::optional<double> name_seconds(const fs::path& file) {
  const std::string s = file.stem().string();
  if (s.empty() || s.size() > 19 || s.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  const long long ns = std::stoll(s);
  return double(ns / 1000000000LL) + double(ns % 1000000000LL) * 1e-9;
}

std::optional<Pose> pose_at(const std::vector<Pose>& traj, double t) {
  if (traj.empty()) return std::nullopt;
  if (t < traj.front().t && t > traj.front().t - kSpanToleranceS) t = traj.front().t;
  if (t > traj.back().t && t < traj.back().t + kSpanToleranceS) t = traj.back().t;
  return interpolate_pose(traj, t);
}

json vec3(const cv::Vec3d& v) {
  return {v[0], v[1], v[2]};
}

json pose_json(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.rotation());
  const Eigen::Vector3d p = T.translation();
  return {{"position_m", {p.x(), p.y(), p.z()}}, {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// Everything checked before anything is written.
struct Inputs {
  std::vector<fs::path> lefts, rights;
  std::vector<double> times;  // per frame, seconds (empty with --poses-by-index)
  std::vector<Pose> traj;
  std::optional<cv::Vec3d> goal;
  cv::Vec3d up;
  bool body = false;                                       // the trajectory is of the body
  Eigen::Isometry3d T_BS = Eigen::Isometry3d::Identity();  // left camera to body
};

Inputs read_inputs(const SequenceArgs& a) {
  Inputs in;
  if (!a.goal.empty()) in.goal = parse_vec3("--goal", a.goal);
  in.up = parse_vec3("--up", a.up);
  if (!(cv::norm(in.up) > 1e-9)) usage("--up '" + a.up + "': must not be zero");
  in.up /= cv::norm(in.up);
  if (a.max_frames < 0) usage("--max-frames must be >= 0");
  std::optional<Eigen::Isometry3d> T_BS;
  try {
    T_BS = read_euroc_T_BS(a.calib);
  } catch (const Error&) {
    T_BS.reset();  // not an EuRoC sensor.yaml: the trajectory is of the camera by default
  }
  const std::string frame = a.poses_frame.empty() ? (T_BS ? "body" : "camera") : a.poses_frame;
  if (frame == "body" && !T_BS)
    usage("--poses-frame body needs the camera's T_BS: give --calib as an EuRoC sensor.yaml");
  in.body = frame == "body";
  if (in.body) in.T_BS = *T_BS;
  in.lefts = image_files(a.left_dir, "--left-dir");
  in.rights = image_files(a.right_dir, "--right-dir");
  if (in.lefts.size() != in.rights.size())
    usage("--left-dir has " + std::to_string(in.lefts.size()) + " images but --right-dir has " +
          std::to_string(in.rights.size()));
  if (a.max_frames > 0 && std::size_t(a.max_frames) < in.lefts.size()) {
    in.lefts.resize(std::size_t(a.max_frames));
    in.rights.resize(std::size_t(a.max_frames));
  }
  if (!a.poses_by_index)
    for (const auto& f : in.lefts) {
      const auto t = name_seconds(f);
      if (!t)
        usage("--left-dir: frame name '" + f.filename().string() +
              "' is not a timestamp in nanoseconds (use --poses-by-index)");
      in.times.push_back(*t);
    }
  const std::string format =
      !a.poses_format.empty()
          ? a.poses_format
          : (fs::path(a.poses).extension() == ".csv" ? std::string("euroc") : std::string("tum"));
  in.traj = format == "euroc" ? read_euroc_groundtruth(a.poses) : read_tum_trajectory(a.poses);
  return in;
}

/// The nearest band's feasible regions, free up to the band's distance.
std::vector<FreeImageRegion> free_regions(const StereoResult& r) {
  std::vector<FreeImageRegion> out;
  if (r.bands.empty()) return out;
  const BandResult& b = r.bands.front();
  for (const FeasibleRegion& f : b.feasible)
    out.push_back({cv::Rect2d(f.bbox_px), f.center_px, b.max_distance_m});
  return out;
}

json no_goal_path() {
  return {{"found", false}, {"reason", "no --goal given"}, {"waypoints", json::array()}};
}

int run(const SequenceArgs& a) {
  const Inputs in = read_inputs(a);
  const StereoParams p;
  const StereoCalibration calib = read_stereo_calibration(a.calib, a.calib_right);
  auto rt = a.flags.make_runtime();
  StereoObstacleDetector det(*rt, calib, p);
  const RectifiedStereo& rig = det.rig();
  Eigen::Isometry3d rect_to_cam = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R1;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R1(i, j) = rig.R1(i, j);
  rect_to_cam.linear() = R1.transpose();
  const cv::Matx33d K(rig.fx, 0, rig.cx, 0, rig.fy, rig.cy, 0, 0, 1);
  PlannerParams pp;
  pp.uav_radius_m = 0.5 * p.uav_diameter_m;
  pp.margin_m = p.margin_m;
  pp.clip_goal_to_window = true;
  PathPlanner planner(pp);

  ensure_output_dir(a.out);
  auto mav = make_mavlink_output(a.mavlink);
  const std::string tmp = a.out + "/.frames.jsonl.tmp";
  std::ofstream lines(tmp);
  if (!lines) throw Error(ErrorCode::Io, tmp + ": cannot create");

  std::unique_ptr<GlobalMap> map;
  std::vector<cv::Vec3f> points;
  std::vector<cv::Vec3d> track;
  PlanResult last_plan;
  FrameStats stats;
  std::size_t processed = 0, skipped = 0;
  const std::size_t n = in.lefts.size();
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<Pose> pose =
        a.poses_by_index ? (i < in.traj.size() ? std::optional<Pose>(in.traj[i]) : std::nullopt)
                         : pose_at(in.traj, in.times[i]);
    if (!pose) {
      ++skipped;
      continue;
    }
    const auto tf = std::chrono::steady_clock::now();
    StereoResult r =
        det.detect(read_image_gray(in.lefts[i].string()), read_image_gray(in.rights[i].string()));
    const Eigen::Isometry3d cam_to_world =
        to_isometry(*pose) * (in.body ? in.T_BS : Eigen::Isometry3d::Identity()) * rect_to_cam;
    const Eigen::Vector3d c = cam_to_world.translation();
    const cv::Vec3d start(c.x(), c.y(), c.z());

    auto tm = std::chrono::steady_clock::now();
    if (!map) {
      GlobalMapParams mp;
      mp.up = in.up;
      mp.ground_height_m = start.dot(in.up) - (r.ground ? r.ground->d : 0.0);
      map = std::make_unique<GlobalMap>(mp);
    }
    points.assign(r.points.begin(), r.points.end());
    map->integrate(points, cam_to_world, pose->t);
    stats.add("map", ms_since(tm));

    tm = std::chrono::steady_clock::now();
    json plan{{"found", false}, {"next_waypoint", nullptr}, {"status", nullptr}};
    if (in.goal) {
      last_plan = planner.plan(*map, start, *in.goal);
      plan["found"] = last_plan.found;
      if (last_plan.found) {
        const NextWaypoint nw =
            next_waypoint(last_plan.waypoints, cam_to_world, K, free_regions(r));
        plan["next_waypoint"] = vec3(nw.waypoint_world);
        plan["status"] = to_string(nw.status);
        plan["length_m"] = last_plan.length_m;
      } else {
        plan["reason"] = last_plan.reason;
      }
    } else {
      plan["reason"] = "no --goal given";
    }
    stats.add("plan", ms_since(tm));
    track.push_back(start);

    json j = json::parse(stereo_result_json(r, p, -1));
    j["frame"] = i;
    j["left"] = in.lefts[i].filename().string();
    j["timestamp"] = pose->t;
    j["pose"] = pose_json(cam_to_world);
    j["plan"] = plan;
    j["map"] = {{"occupied_cells", map->occupied_cells()}, {"known_cells", map->known_cells()}};
    lines << j.dump() << "\n";
    publish_stereo_fan(mav.get(), a.mavlink, det, r);
    add_stereo_timing(stats, r.timing);
    stats.add("frame", ms_since(tf));
    ++processed;
    progress_line("frame " + std::to_string(i + 1) + "/" + std::to_string(n));
  }
  progress_line("");
  lines.close();
  if (processed == 0) {
    fs::remove(tmp);
    throw Error(ErrorCode::Io, "--poses " + a.poses + ": no frame of --left-dir " + a.left_dir +
                                   " lies within the trajectory");
  }
  if (!lines) throw Error(ErrorCode::Io, tmp + ": write failed");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  GlobalMap::PngOptions po;
  po.track_world = track;
  if (last_plan.found) po.path_world = last_plan.waypoints;
  write_image(a.out + "/map.png", map->to_png(po));
  map->write_ply(a.out + "/map.ply");
  map->write_octomap_bt(a.out + "/map.bt");
  write_file(a.out + "/path.json",
             in.goal ? path_json(last_plan) + "\n" : no_goal_path().dump(2) + "\n");
  fs::rename(tmp, a.out + "/frames.jsonl");
  json s{{"frames", n},
         {"processed", processed},
         {"skipped_outside_trajectory", skipped},
         {"wall_s", wall},
         {"fps", processed / std::max(wall, 1e-9)},
         {"latency_ms", stats.to_json()},
         {"backend", rt->describe()},
         {"poses_frame", in.body ? "body" : "camera"},
         {"pose_frame", "rectified left camera to world (x right, y down, z forward)"},
         {"map",
          {{"cell_m", map->params().cell_m},
           {"occupied_cells", map->occupied_cells()},
           {"known_cells", map->known_cells()},
           {"memory_bytes", map->memory_bytes()}}},
         {"path_found", in.goal ? json(last_plan.found) : json(nullptr)}};
  write_file(a.out + "/summary.json", s.dump(2) + "\n");
  std::cout << processed << "/" << n << " frames (" << skipped << " outside the trajectory), "
            << s["fps"].get<double>() << " fps, " << map->occupied_cells()
            << " occupied cells, path " << (last_plan.found ? "found" : "not found") << "; wrote "
            << a.out << "/{frames.jsonl,summary.json,map.png,map.ply,map.bt,path.json}\n";
  return 0;
}

}  // namespace

void add_sequence(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "sequence", "Stereo over a posed recording: global map, path to --goal, next waypoint");
  auto a = std::make_shared<SequenceArgs>();
  cmd->add_option("--calib", a->calib,
                  "calibration: OpenCV YAML/XML, EuRoC sensor.yaml (left), or fx cx cy baseline")
      ->required();
  cmd->add_option("--calib-right", a->calib_right, "EuRoC sensor.yaml of the right camera");
  cmd->add_option("--left-dir", a->left_dir, "left frames (name order; names in ns)")->required();
  cmd->add_option("--right-dir", a->right_dir, "right frames (name order)")->required();
  cmd->add_option("--poses", a->poses, "trajectory file (TUM, or EuRoC CSV)")->required();
  cmd->add_option("--poses-format", a->poses_format,
                  "tum | euroc (default: euroc for .csv, else tum)")
      ->check(CLI::IsMember({"tum", "euroc"}));
  cmd->add_option("--poses-frame", a->poses_frame,
                  "body | camera (default: body when --calib has T_BS)")
      ->check(CLI::IsMember({"body", "camera"}));
  cmd->add_flag("--poses-by-index", a->poses_by_index,
                "pose i for frame i (default: by the frame name's timestamp, interpolated)");
  cmd->add_option("--goal", a->goal, "goal X,Y,Z in the world frame, metres");
  cmd->add_option("--up", a->up, "world up vector X,Y,Z (default 0,0,1)");
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->add_option("--max-frames", a->max_frames, "use only the first N frames (0 = all)");
  a->flags.add_to(cmd);
  add_mavlink_options(cmd, a->mavlink);
  cmd->callback([&action, a] { action = [a] { return run(*a); }; });
}

}  // namespace uav::cli
