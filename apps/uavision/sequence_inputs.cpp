// Option checks, trajectory reading, frame source opening and per-frame pose lookup for
// `uavision sequence`.
#include "sequence_inputs.hpp"

#include <filesystem>

#include "arg_parsing.hpp"
#include "stereo_shared.hpp"
#include "uav/error.hpp"

namespace uav::cli {

namespace fs = std::filesystem;

namespace {

/// Frames this close outside the trajectory's span (seconds) take its end pose: the text
/// timestamps of a TUM file and the nanosecond file names may round apart by an ulp.
constexpr double kSpanToleranceS = 1e-6;

[[noreturn]] void usage(const std::string& what) {
  throw Error(ErrorCode::InvalidArgument, what);
}

std::optional<Pose> pose_at(const std::vector<Pose>& traj, double t) {
  if (traj.empty()) return std::nullopt;
  if (t < traj.front().t && t > traj.front().t - kSpanToleranceS) t = traj.front().t;
  if (t > traj.back().t && t < traj.back().t + kSpanToleranceS) t = traj.back().t;
  return interpolate_pose(traj, t);
}

/// Checks that exactly one input is given and that it suits the camera.
void check_input_choice(const SequenceArgs& a, bool mono) {
  const bool dirs = !a.left_dir.empty() || !a.right_dir.empty();
  const int given = int(dirs) + int(!a.frames_dir.empty()) + int(!a.video.empty()) +
                    int(a.camera_index.has_value());
  const char* inputs = mono ? "--frames-dir, --video or --camera-index"
                            : "--left-dir with --right-dir, --video or --camera-index";
  if (given == 0) usage(std::string("sequence: give one input: ") + inputs);
  if (given > 1) usage(std::string("sequence: give only one input of ") + inputs);
  if (mono && dirs) usage("--camera mono reads --frames-dir, not --left-dir / --right-dir");
  if (!mono && !a.frames_dir.empty())
    usage("--frames-dir is for --camera mono; stereo reads --left-dir and --right-dir");
  if (dirs && (a.left_dir.empty() || a.right_dir.empty()))
    usage("--left-dir and --right-dir go together");
  if (a.time_offset && (dirs || !a.frames_dir.empty()))
    usage("--time-offset is for --video and --camera-index (frame names are times)");
}

std::vector<fs::path> first_n(std::vector<fs::path> files, int n) {
  if (n > 0 && std::size_t(n) < files.size()) files.resize(std::size_t(n));
  return files;
}

/// Opens the source; for directories checks every frame name up front when poses go by time.
void open_source(const SequenceArgs& a, SequenceInputs& in) {
  const bool stereo = !in.mono;
  if (!a.video.empty()) {
    in.source = video_source(a.video, stereo, a.tuning.input_bits);
    in.source_name = "video " + a.video;
    return;
  }
  if (a.camera_index) {
    in.source = camera_source(*a.camera_index, stereo, a.tuning.input_bits);
    in.source_name = "camera " + std::to_string(*a.camera_index);
    return;
  }
  std::vector<fs::path> lefts, rights;
  const char* flag = in.mono ? "--frames-dir" : "--left-dir";
  lefts = first_n(image_files(in.mono ? a.frames_dir : a.left_dir, flag), a.max_frames);
  if (stereo) {
    rights = first_n(image_files(a.right_dir, "--right-dir"), a.max_frames);
    if (lefts.size() != rights.size())
      usage("--left-dir has " + std::to_string(lefts.size()) + " images but --right-dir has " +
            std::to_string(rights.size()));
  }
  if (!a.poses_by_index)
    for (const auto& f : lefts)
      if (!name_seconds(f))
        usage(std::string(flag) + ": frame name '" + f.filename().string() +
              "' is not a timestamp in nanoseconds (use --poses-by-index)");
  in.source = directory_source(std::move(lefts), std::move(rights), a.tuning.input_bits);
  in.source_name = "directories";
}

}  // namespace

void check_sequence_args(const SequenceArgs& a) {
  const bool mono = a.camera == "mono";
  check_input_choice(a, mono);
  if (!a.goal.empty()) parse_vec3("--goal", a.goal);
  const cv::Vec3d up = parse_vec3("--up", a.up);
  if (!(cv::norm(up) > 1e-9)) usage("--up '" + a.up + "': must not be zero");
  if (a.max_frames < 0) usage("--max-frames must be >= 0");
  if (a.realtime_fps < 0) usage("--realtime must be > 0 frames per second");
  if (a.queue < 1) usage("--queue must be >= 1");
  if (mono && !(a.min_baseline > 0)) usage("--min-baseline must be > 0");
  if (mono && a.mavlink.enabled())
    usage(
        "--mavlink and --mavlink-file apply only to --camera stereo (the mono pipeline "
        "publishes no obstacle fan)");
  if (!mono) a.tuning.params();  // the stereo tuning flags
}

SequenceInputs read_sequence_inputs(const SequenceArgs& a) {
  check_sequence_args(a);
  SequenceInputs in;
  in.mono = a.camera == "mono";
  if (!a.goal.empty()) in.goal = parse_vec3("--goal", a.goal);
  in.up = parse_vec3("--up", a.up);
  in.up /= cv::norm(in.up);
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
  const std::string format =
      !a.poses_format.empty()
          ? a.poses_format
          : (fs::path(a.poses).extension() == ".csv" ? std::string("euroc") : std::string("tum"));
  in.traj = format == "euroc" ? read_euroc_groundtruth(a.poses) : read_tum_trajectory(a.poses);
  open_source(a, in);
  if (!a.video.empty() || a.camera_index)
    in.time_offset_s = a.time_offset ? *a.time_offset : in.traj.front().t;
  return in;
}

std::optional<Eigen::Isometry3d> frame_pose(const SequenceArgs& a, const SequenceInputs& in,
                                            const SourceFrame& f, double& stamp_s) {
  std::optional<Pose> pose;
  if (a.poses_by_index) {
    if (f.index < in.traj.size()) pose = in.traj[f.index];
  } else if (f.time_s) {
    pose = pose_at(in.traj, *f.time_s + in.time_offset_s);
  }
  if (!pose) return std::nullopt;
  stamp_s = pose->t;
  return to_isometry(*pose) * (in.body ? in.T_BS : Eigen::Isometry3d::Identity());
}

}  // namespace uav::cli
