// run_fly: frames from the source, the pose at each frame's capture time, the stereo detector,
// the levelled fan sent to the autopilot, the map and the plan; outputs on the way and at the
// end (also after SIGINT / SIGTERM).
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "arg_parsing.hpp"
#include "fan_orientation.hpp"
#include "fly.hpp"
#include "fly_course.hpp"
#include "fly_sources.hpp"
#include "frame_stats.hpp"
#include "map_outputs.hpp"
#include "uav/calibration.hpp"
#include "uav/error.hpp"
#include "uav/global_map.hpp"
#include "uav/image_io.hpp"
#include "uav/mavlink_connection.hpp"
#include "uav/mavlink_pose.hpp"
#include "uav/planner.hpp"
#include "uav/poses.hpp"
#include "uav/stereo_detector.hpp"
#include "uav/stereo_fan.hpp"
#include "uav/synth.hpp"

namespace uav::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kStalePoseS = 0.5;  // an older pose stops map updates for the frame
constexpr double kStaleFanS = 0.5;   // a fan of an older capture is never sent
constexpr double kStatusPeriodS = 1.0;
// The slowest fan rate the autopilot's collision prevention is safe with (README: "Slow
// fans"): PX4 drops obstacle data 0.5 s after it arrives, so below 2 Hz it flies on gaps and on
// pictures up to 1 / rate + latency old (the closed loop stopped 0.26-0.33 m from a wall at
// 1.8 Hz, against 0.9-1.0 m at 4-6 Hz).
constexpr double kMinFanHz = 2.0;

std::atomic<int> g_stop_signal{0};
extern "C" void on_stop_signal(int sig) {
  g_stop_signal = sig;
}

/// Installs SIGINT / SIGTERM handlers that ask the loop to stop; restores the old ones.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    old_int_ = std::signal(SIGINT, on_stop_signal);
    old_term_ = std::signal(SIGTERM, on_stop_signal);
  }
  ~StopSignals() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

Eigen::Isometry3d mount_from(const std::string& text) {
  const cv::Vec3d rpy = parse_vec3("--camera-mount", text);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = camera_to_body_rotation(rpy[0], rpy[1], rpy[2]);
  return T;
}

/// Current resident set size, MiB (/proc/self/statm), for the soak's growth check.
double rss_mb() {
  std::ifstream statm("/proc/self/statm");
  double pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return pages_resident * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

/// Nearest in-view range of a fan, metres; nullopt when every sector is clear.
std::optional<double> nearest_m(const ObstacleDistance& od) {
  std::optional<double> best;
  for (int i = 0; i < od.elements_in_view; ++i)
    if (od.distances_cm[i] <= od.max_distance_cm)
      best = std::min(best.value_or(1e9), od.distances_cm[i] / 100.0);
  return best;
}

json counters_json(const MavlinkCounters& c) {
  return {{"sent", c.sent},
          {"send_errors", c.send_errors},
          {"received", c.received},
          {"crc_errors", c.crc_errors},
          {"truncated", c.truncated},
          {"unknown", c.unknown},
          {"read_errors", c.read_errors},
          {"last_error", c.last_error}};
}

/// Removes a temporary file when it goes out of scope (nothing when it was renamed).
struct TempFile {
  std::string path;
  ~TempFile() {
    std::error_code ec;
    fs::remove(path, ec);
  }
};

/// Where the frames come from and the rig they were taken with.
struct Inputs {
  std::optional<SimCourse> course;
  StereoCalibration calib;
  std::string source_name;
  std::vector<Pose> traj;  ///< --pose FILE
  std::string pose_mode;   ///< mavlink | file | none
  Eigen::Isometry3d camera_to_body = Eigen::Isometry3d::Identity();
};

Inputs read_inputs(const FlyArgs& a) {
  Inputs in;
  in.pose_mode = a.pose.empty() ? (a.mavlink.link.empty() ? "none" : "mavlink")
                 : (a.pose == "mavlink" || a.pose == "none") ? a.pose
                                                             : "file";
  if (!a.sim.empty()) {
    in.course = read_course(a.sim);
    in.calib = synth::rectified_calibration(in.course->camera);
    in.camera_to_body = in.course->camera_to_body;
    in.source_name = "sim " + a.sim;
  } else {
    in.calib = read_stereo_calibration(a.calib, a.calib_right);
    in.camera_to_body = mount_from(a.camera_mount);
  }
  if (in.pose_mode == "file") in.traj = read_tum_trajectory(a.pose);
  return in;
}

std::unique_ptr<LiveSource> open_source(const FlyArgs& a, Inputs& in,
                                        const MavlinkPoseTracker& tracker) {
  if (in.course) return sim_source(*in.course, tracker);
  if (a.camera_index) {
    in.source_name = "camera " + std::to_string(*a.camera_index);
    return feed_source(camera_source(*a.camera_index, true, a.tuning.input_bits), 0);
  }
  if (!a.video.empty()) {
    in.source_name = "video " + a.video;
    return feed_source(video_source(a.video, true, a.tuning.input_bits), a.realtime_fps);
  }
  in.source_name = "directories";
  return feed_source(directory_source(image_files(a.left_dir, "--left-dir"),
                                      image_files(a.right_dir, "--right-dir"), a.tuning.input_bits),
                     a.realtime_fps);
}

}  // namespace

int run_fly(const FlyArgs& a) {
  check_fly_args(a);
  Inputs in = read_inputs(a);
  const std::optional<cv::Vec3d> goal =
      a.goal.empty() ? std::nullopt : std::optional<cv::Vec3d>(parse_vec3("--goal", a.goal));
  const StereoParams sp = a.tuning.params();
  auto rt = a.flags.make_runtime();
  std::optional<StereoObstacleDetector> det;
  Eigen::Isometry3d rect_to_cam = Eigen::Isometry3d::Identity();
  // The detector, warmed up (OpenCL programs are built on the first frame: seconds). A
  // calibration with an image size builds it now, before the link opens; one without takes
  // the first frame's size (with_image_size), and that frame waits for the warm-up.
  const auto build_detector = [&](const StereoCalibration& calib) {
    det.emplace(*rt, calib, sp);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) rect_to_cam.linear()(i, j) = det->rig().R1(j, i);
    const cv::Mat blank(det->rig().size, CV_8UC1, cv::Scalar(128));
    det->detect(blank, blank);
  };
  if (!in.calib.left.image_size.empty()) build_detector(in.calib);
  ensure_output_dir(a.out);
  const std::string tmp = a.out + "/.frames.jsonl.tmp";
  std::ofstream lines(tmp);
  if (!lines) throw Error(ErrorCode::Io, tmp + ": cannot create");
  const TempFile tmp_guard{tmp};  // an error half-way leaves no partial frames file

  MavlinkPoseTracker tracker;
  std::atomic<MavlinkConnection*> conn_ptr{nullptr};
  std::unique_ptr<MavlinkConnection> conn;
  if (!a.mavlink.link.empty()) {
    std::vector<std::unique_ptr<MavlinkSink>> extra;
    if (!a.mavlink.file.empty()) extra.push_back(std::make_unique<MavlinkFileSink>(a.mavlink.file));
    conn = std::make_unique<MavlinkConnection>(
        open_mavlink_transport(a.mavlink.link),
        MavlinkLink(std::uint8_t(a.mavlink.sysid), std::uint8_t(a.mavlink.compid)),
        [&tracker, &conn_ptr](const mavlink::Message& m, double t) {
          const std::optional<mavlink::Timesync> answer = tracker.on_message(m, t);
          if (MavlinkConnection* c = conn_ptr.load(); answer && c) c->send_timesync(*answer);
        },
        std::move(extra));
    conn_ptr = conn.get();
  }
  const StopSignals signals;
  std::unique_ptr<LiveSource> source = open_source(a, in, tracker);

  const PlannerParams pp = a.map.planner_params(sp.vehicle.diameter_m, sp.vehicle.margin_m);
  PathPlanner planner(pp);
  const cv::Vec3d up = in.pose_mode == "file" ? cv::normalize(parse_vec3("--up", a.up))
                                              : cv::Vec3d(0, 0, -1);  // NED: up = -D
  const Eigen::Vector3d down(-up[0], -up[1], -up[2]);
  std::optional<FlightMap> flight;  // made at the first fresh pose (the world's up is known then)
  GlobalMap* map = nullptr;
  PlanResult last_plan;
  std::vector<cv::Vec3d> track;
  FrameStats stats;
  std::size_t processed = 0, fans_sent = 0, fans_stale = 0, stale_pose_frames = 0;
  std::optional<double> last_pose_age_ms;
  const double t0 = steady_seconds();
  double last_status = -1, last_sync = -1, rss_after_1min = 0;
  std::size_t window_frames = 0, window_fans_from = 0, slow_fan_windows = 0;
  std::optional<double> slowest_fan_hz;
  double window_latency_ms = 0;
  LiveFrame lf;
  int input_bits = 0;  // the bit depth of the first frame (0: no frame)
  while (!g_stop_signal) {
    const double now0 = steady_seconds();
    if (a.duration_s > 0 && now0 - t0 >= a.duration_s) break;
    if (conn && now0 - last_sync >= 1.0) {
      conn->send_timesync(tracker.timesync_request(now0));
      last_sync = now0;
    }
    if (rss_after_1min == 0 && now0 - t0 >= 60) rss_after_1min = rss_mb();
    if (!source->next(lf, 0.1)) {
      if (source->ended()) break;
      continue;
    }
    // How long the frame was ready (captured, and rendered for --sim) before processing.
    const double wait_ms = (steady_seconds() - lf.capture_s - lf.render_s) * 1e3;
    const SourceFrame& f = lf.frame;
    if (!det) build_detector(with_image_size(in.calib, f.left.size(), f.name));
    if (processed == 0) input_bits = f.bits;
    // The pose of the rectified left camera at the capture time.
    std::optional<Eigen::Isometry3d> cam_to_world;
    std::optional<double> pose_age_s;
    Eigen::Matrix3d body_to_world = Eigen::Matrix3d::Identity();
    if (in.pose_mode == "mavlink") {
      if (const std::optional<VehiclePose> vp = tracker.pose_at(lf.capture_s)) {
        cam_to_world = vp->body_to_ned * in.camera_to_body * rect_to_cam;
        body_to_world = vp->body_to_ned.linear();
        pose_age_s = vp->age_s;
      }
    } else if (in.pose_mode == "file" && f.time_s) {
      if (const std::optional<Pose> p = interpolate_pose(in.traj, *f.time_s)) {
        cam_to_world = to_isometry(*p) * rect_to_cam;
        body_to_world = cam_to_world->linear();
        pose_age_s = 0;
      }
    }
    const bool fresh = cam_to_world && pose_age_s && *pose_age_s <= kStalePoseS;
    if (!fresh) ++stale_pose_frames;
    if (pose_age_s) last_pose_age_ms = *pose_age_s * 1e3;

    det->set_expected_up(fresh
                             ? std::optional<cv::Vec3d>(up_in_camera(cam_to_world->linear(), down))
                             : std::nullopt);
    // The fan goes out as soon as the depth and the ground are known; the bands, obstacles
    // and 3-D points of the frame follow.
    double latency_ms = 0;
    ObstacleDistance od;
    bool send = false;
    det->set_depth_ready([&](const StereoResult& partial) {
      ObstacleDistanceParams fan_params = a.mavlink.params();
      if (cam_to_world) orient_fan(fan_params, cam_to_world->linear(), body_to_world, down);
      od = obstacle_distance_from_stereo(partial, det->rig(), det->params(), fan_params);
      const std::optional<std::uint64_t> remote = tracker.remote_usec(lf.capture_s);
      od.time_usec = remote ? *remote : std::uint64_t(std::llround(lf.capture_s * 1e6));
      const double send_time = steady_seconds();
      send = send_time - lf.capture_s - lf.render_s <= kStaleFanS;
      if (conn && send) {
        conn->send_obstacle_distance(od);
        ++fans_sent;
      } else if (conn) {
        ++fans_stale;
      }
      latency_ms = (send_time - lf.capture_s - lf.render_s) * 1e3;
    });
    const StereoResult r = det->detect(f.left, f.right);
    det->set_depth_ready(nullptr);  // it refers to this frame's locals
    const double detected_at = steady_seconds();
    stats.add("capture_to_send", latency_ms);
    if (lf.render_s > 0) stats.add("render", lf.render_s * 1e3);
    stats.add("detect", r.timing.total);

    json plan{{"found", false}};
    if (fresh) {
      const Eigen::Vector3d c = cam_to_world->translation();
      const cv::Vec3d start(c.x(), c.y(), c.z());
      track.push_back(start);
      if (!flight) flight.emplace(a.map, up);
      flight->observe_ground(
          start, r.ground ? std::optional<double>(r.ground->d) : std::nullopt,
          stereo_map_params(det->disparity_sigma_px(), det->rig().fx * det->rig().baseline,
                            det->point_spacing_rad()));
      map = flight->map();
      if (map) {
        const std::vector<cv::Vec3f> points(r.points.begin(), r.points.end());
        map->integrate(points, *cam_to_world, lf.capture_s);
        map->clear_footprint(start, pp.uav_radius_m, lf.capture_s);
        if (goal) {
          last_plan = planner.plan(*map, start, *goal);
          plan["found"] = last_plan.found;
          if (!last_plan.found) plan["reason"] = last_plan.reason;
        }
      }
    }
    const std::optional<double> near = nearest_m(od);
    json j{{"frame", f.index},
           {"name", f.name},
           {"capture_s", lf.capture_s - t0},
           {"time_usec", od.time_usec},
           {"pose_age_ms", pose_age_s ? json(*pose_age_s * 1e3) : json(nullptr)},
           {"pose_stale", !fresh},
           {"map_updated", fresh && map != nullptr},
           {"fan_sent", conn && send},
           {"nearest_m", near ? json(*near) : json(nullptr)},
           {"capture_to_send_ms", latency_ms},
           {"wait_ms", wait_ms},
           {"detect_ms", r.timing.total},
           {"render_ms", lf.render_s * 1e3},
           {"map_ms", (steady_seconds() - detected_at) * 1e3},
           {"input_bits", f.bits},
           {"plan", plan}};
    if (cam_to_world) {
      const Eigen::Vector3d p = cam_to_world->translation();
      j["position_ned_m"] = {p.x(), p.y(), p.z()};
    }
    lines << j.dump() << "\n";
    ++processed;
    ++window_frames;
    window_latency_ms += latency_ms;
    const double now = steady_seconds();
    if (now - last_status >= kStatusPeriodS) {
      const MavlinkCounters c = conn ? conn->counters() : MavlinkCounters{};
      std::ostringstream s;
      s.precision(3);
      s << "fly: " << window_frames / std::max(now - last_status, 1e-3) << " fps, latency "
        << window_latency_ms / std::max<std::size_t>(window_frames, 1) << " ms, pose age "
        << (pose_age_s ? std::to_string(int(*pose_age_s * 1e3)) + " ms" : std::string("-"))
        << ", nearest " << (near ? std::to_string(*near).substr(0, 4) + " m" : std::string("clear"))
        << ", link sent " << c.sent << " err " << c.send_errors << " rx " << c.received << " crc "
        << c.crc_errors;
      const double fan_hz = (fans_sent - window_fans_from) / std::max(now - last_status, 1e-3);
      if (conn && last_status >= 0) {
        slowest_fan_hz = std::min(slowest_fan_hz.value_or(fan_hz), fan_hz);
        if (fan_hz < kMinFanHz) {
          ++slow_fan_windows;
          s << ", SLOW FANS " << fan_hz << " Hz < " << kMinFanHz
            << " Hz: collision prevention may stop too late";
        }
      }
      if (last_status >= 0) std::cerr << s.str() << "\n";
      last_status = now;
      window_frames = 0;
      window_fans_from = fans_sent;
      window_latency_ms = 0;
    }
  }
  source.reset();  // stop rendering before the outputs
  lines.close();
  const double wall = steady_seconds() - t0;
  fs::rename(tmp, a.out + "/frames.jsonl");
  if (map) write_map_files(a.out, *map, track, last_plan);
  write_file(a.out + "/path.json",
             goal && map ? path_json(last_plan) + "\n"
                         : json{{"found", false},
                                {"reason", goal ? "no map (no fresh pose with a ground plane)"
                                                : "no --goal given"},
                                {"waypoints", json::array()}}
                                   .dump(2) +
                               "\n");
  json mav = nullptr;
  if (conn) {
    const MavlinkCounters c = conn->counters();
    mav = counters_json(c);
    mav["link"] = conn->describe();
    mav["last_pose_age_ms"] = last_pose_age_ms ? json(*last_pose_age_ms) : json(nullptr);
    mav["time_source"] = tracker.time_source();
    mav["attitude_source"] = tracker.attitude_source();
    mav["autopilot_restarts"] = tracker.resets();
    mav["obstacle_distance_sent"] = fans_sent;
    mav["obstacle_distance_stale_not_sent"] = fans_stale;
    mav["obstacle_distance_hz"] = fans_sent / std::max(wall, 1e-9);
    mav["fan_rate_floor_hz"] = kMinFanHz;
    mav["slow_fan_seconds"] = slow_fan_windows;
    mav["slowest_fan_hz"] = slowest_fan_hz ? json(*slowest_fan_hz) : json(nullptr);
  }
  json warnings = json::array();
  if (slow_fan_windows > 0) {
    std::ostringstream w;
    w << "obstacle fans fell below " << kMinFanHz << " Hz in " << slow_fan_windows
      << " of the status seconds (slowest " << *slowest_fan_hz
      << " Hz): the autopilot's collision prevention may stop too late (README: Slow fans)";
    warnings.push_back(w.str());
    std::cerr << "fly: warning: " << w.str() << "\n";
  }
  json s{{"command", "fly"},
         {"source", in.source_name},
         {"pose", in.pose_mode},
         {"frames", source ? 0 : processed},
         {"processed", processed},
         {"stale_pose_frames", stale_pose_frames},
         {"wall_s", wall},
         {"fps", processed / std::max(wall, 1e-9)},
         {"latency_ms", stats.to_json()},
         {"mavlink", mav},
         {"peak_rss_mb", peak_rss_mb()},
         {"rss_mb", rss_mb()},
         {"rss_after_1min_mb", rss_after_1min > 0 ? json(rss_after_1min) : json(nullptr)},
         {"backend", rt->describe()},
         {"input_bits", input_bits},
         {"stopped_by", g_stop_signal == SIGINT    ? "SIGINT"
                        : g_stop_signal == SIGTERM ? "SIGTERM"
                                                   : "end"},
         {"map",
          map ? json{{"occupied_cells", map->occupied_cells()}, {"known_cells", map->known_cells()}}
              : json(nullptr)},
         {"path_found", goal ? json(last_plan.found) : json(nullptr)},
         {"warnings", warnings}};
  write_file(a.out + "/summary.json", s.dump(2) + "\n");
  std::cout << processed << " frames, " << s["fps"].get<double>() << " fps, " << fans_sent
            << " fans sent; wrote " << a.out << "/{frames.jsonl,summary.json,path.json"
            << (map ? ",map.png,map.ply,map.bt" : "") << "}\n";
  return 0;
}

}  // namespace uav::cli
