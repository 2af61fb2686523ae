// uavision fly: options and their checks (the loop is in fly_loop.cpp).
#include <CLI/CLI.hpp>
#include <memory>

#include "arg_parsing.hpp"
#include "fly.hpp"
#include "uav/error.hpp"

namespace uav::cli {

namespace {

bool given(const FlyArgs& a, const std::string& flag) {
  return std::find(a.given.begin(), a.given.end(), flag) != a.given.end();
}

[[noreturn]] void usage(const std::string& what) {
  throw Error(ErrorCode::InvalidArgument, what);
}

}  // namespace

void check_fly_args(const FlyArgs& a) {
  const int sources = int(!a.sim.empty()) + int(a.camera_index.has_value()) +
                      int(!a.video.empty()) + int(!a.left_dir.empty() || !a.right_dir.empty());
  if (sources != 1)
    usage(
        "fly: give exactly one source: --sim COURSE.json, --camera-index N, --video FILE or "
        "--left-dir/--right-dir");
  if (!a.sim.empty()) {
    for (const char* flag : {"--calib", "--calib-right", "--realtime", "--camera-mount"})
      if (given(a, flag))
        usage(std::string(flag) +
              " does not apply to --sim (the course gives the camera and its mounting)");
    if (a.mavlink.link.empty()) usage("--sim needs --mavlink LINK (the autopilot's pose)");
    if (!a.pose.empty() && a.pose != "mavlink")
      usage("--pose " + a.pose + " does not apply to --sim (it renders at the MAVLink pose)");
  } else {
    if (a.calib.empty()) usage("fly: --calib FILE is required (except with --sim)");
    if (given(a, "--realtime") && a.left_dir.empty() && a.video.empty())
      usage("--realtime applies only to --left-dir/--right-dir and --video");
    if ((a.left_dir.empty()) != (a.right_dir.empty()))
      usage("--left-dir and --right-dir go together");
  }
  if (a.pose == "mavlink" && a.mavlink.link.empty()) usage("--pose mavlink needs --mavlink LINK");
  if (a.pose == "none" && given(a, "--goal"))
    usage("--goal does not apply to --pose none (no map without a pose)");
  if (given(a, "--camera-mount") && a.pose != "mavlink" &&
      !(a.pose.empty() && !a.mavlink.link.empty()))
    usage("--camera-mount applies only to --pose mavlink");
  const bool file_pose = !a.pose.empty() && a.pose != "mavlink" && a.pose != "none";
  if (given(a, "--up") && !file_pose) usage("--up applies only to --pose FILE (MAVLink is NED)");
  if (!(cv::norm(parse_vec3("--up", a.up)) > 1e-9)) usage("--up '" + a.up + "': must not be zero");
  parse_vec3("--camera-mount", a.camera_mount);
  if (!a.goal.empty()) parse_vec3("--goal", a.goal);
  if (!(a.duration_s >= 0)) usage("--duration: expected seconds >= 0");
  a.tuning.params();
}

void add_fly(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "fly",
      "Live loop with an autopilot: pose in over MAVLink, a levelled OBSTACLE_DISTANCE "
      "out, global map and path to --goal (camera, video, directories or --sim)");
  auto a = std::make_shared<FlyArgs>();
  cmd->add_option("--calib", a->calib, "stereo calibration (OpenCV YAML/XML, EuRoC, fx cx cy b)");
  cmd->add_option("--calib-right", a->calib_right, "EuRoC sensor.yaml of the right camera");
  cmd->add_option("--camera-index", a->camera_index,
                  "camera device N (OpenCV videoio), stereo frames side by side");
  cmd->add_option("--video", a->video,
                  "video file or GStreamer pipeline, stereo frames side by side");
  cmd->add_option("--left-dir", a->left_dir, "left frames (name order)");
  cmd->add_option("--right-dir", a->right_dir, "right frames (name order)");
  cmd->add_option("--realtime", a->realtime_fps,
                  "--left-dir/--video: deliver frames at FPS (latest frame wins)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--sim", a->sim,
                  "simulator: render COURSE.json (contracts/course.schema.json) at the pose "
                  "the autopilot reports");
  cmd->add_option("--pose", a->pose,
                  "mavlink (the autopilot's local NED pose), FILE (TUM trajectory of the "
                  "camera, by frame time) or none (default: mavlink with --mavlink, else none)");
  cmd->add_option("--camera-mount", a->camera_mount,
                  "camera on the body: roll,pitch,yaw degrees (default 0,0,0: looking along "
                  "body x)");
  cmd->add_option("--goal", a->goal,
                  "goal N,E,D in the local NED frame, metres (--pose FILE: the file's world)");
  cmd->add_option("--up", a->up, "--pose FILE: world up vector X,Y,Z (default 0,0,1)");
  cmd->add_option("--duration", a->duration_s,
                  "stop after S seconds (default: run until the "
                  "source ends or SIGINT/SIGTERM)");
  cmd->add_option("--out", a->out, "output directory")->required();
  a->tuning.add_to(cmd);
  a->map.add_to(cmd);
  a->flags.add_to(cmd);
  add_mavlink_options(cmd, a->mavlink);
  cmd->callback([&action, a, cmd] {
    for (const CLI::Option* o : cmd->get_options())
      if (o->count() > 0) a->given.push_back(o->get_name());
    check_fly_args(*a);  // at parse time: exit code 2
    action = [a] { return run_fly(*a); };
  });
}

}  // namespace uav::cli
