// uavision synth: renders a synthetic scene with exact ground truth — a stereo pair (default),
// a moving-camera pair (--mono) or a flight sequence (--sequence N, stereo or --mono) — into
// --out DIR.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "commands.hpp"
#include "uav/error.hpp"
#include "uav/formats.hpp"
#include "uav/image_io.hpp"
#include "uav/synth.hpp"

namespace uav::cli {

namespace {

using nlohmann::json;
using namespace uav::synth;

struct SynthArgs {
  std::string out, size = "640x480";
  unsigned seed = 1;
  double baseline = 0.12, focal = 450, noise = 1.0, fps = 20, speed = 1.5;
  bool low_texture = false, mono = false;
  int sequence = 0;
  std::string course = "weave";  ///< --course weave | gap
  int jpeg_quality = 0;          ///< --jpeg-quality: sequence frames as JPEG (0 = PNG)
};

const double kBands[] = {2.0, 4.5};  // the stereo method's default distance bands, metres

cv::Size parse_size(const std::string& s) {
  int w = 0, h = 0;
  char x = 0;
  if (std::sscanf(s.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X') || w < 16 ||
      h < 16 || w > 8192 || h > 8192)
    throw Error(ErrorCode::InvalidArgument, "--size '" + s + "': expected WxH, 16..8192 each");
  return {w, h};
}

json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

json world_shape(const Obstacle& o) {
  json j{{"base_m", vec(o.base)}, {"yaw_rad", o.yaw},   {"width_m", o.width},
         {"height_m", o.height},  {"depth_m", o.depth}, {"textured", o.textured}};
  if (o.kind == ObstacleKind::Frame) {
    j["bar_m"] = o.bar;
    j["sill_m"] = o.sill;
  }
  j["kind"] = to_string(o.kind);
  j["id"] = o.id;
  return j;
}

json obstacles_json(const SynthScene& scene, const std::vector<ObstacleTruth>& truth) {
  json list = json::array();
  for (const ObstacleTruth& t : truth) {
    const Eigen::Vector3d centre =
        t.visible() ? t.visible_centroid : 0.5 * (t.aabb_min + t.aabb_max);
    json bands = json::array();
    for (double b : kBands) bands.push_back(t.within(b));
    list.push_back({{"id", t.id},
                    {"kind", to_string(t.kind)},
                    {"textured", t.textured},
                    {"visible", t.visible()},
                    {"bbox_px", {t.bbox.x, t.bbox.y, t.bbox.width, t.bbox.height}},
                    {"area_px", t.area_px},
                    {"min_distance_m", t.min_depth},
                    {"median_distance_m", t.median_depth},
                    {"centroid_m", vec(centre)},
                    {"size_m", vec(t.aabb_max - t.aabb_min)},
                    {"aabb_min_m", vec(t.aabb_min)},
                    {"aabb_max_m", vec(t.aabb_max)},
                    {"in_bands", bands},
                    {"world", world_shape(scene.obstacles[std::size_t(t.id)])}});
  }
  return list;
}

json camera_json(const SynthCamera& c) {
  return {{"fx", c.fx},
          {"fy", c.fy},
          {"cx", c.cx},
          {"cy", c.cy},
          {"baseline_m", c.baseline},
          {"image_size", {c.size.width, c.size.height}}};
}

json header(const SynthArgs& a, const SynthCamera& cam, const char* frame) {
  return {{"seed", a.seed},
          {"frame", frame},
          {"units", "metres; distances are camera-frame z; bbox_px is [x, y, width, height]"},
          {"camera", camera_json(cam)},
          {"bands_m", kBands}};
}

int run_stereo(const SynthArgs& a, const SynthScene& scene, const SynthCamera& cam,
               const RenderOptions& ro) {
  const SynthStereo s = render_stereo(scene, cam, ro);
  write_image(a.out + "/left.png", s.left.image);
  write_image(a.out + "/right.png", s.right.image);
  write_stereo_calibration(a.out + "/calib.yaml", rectified_calibration(cam));
  write_pfm(a.out + "/gt_disparity.pfm", s.disparity);
  write_pfm(a.out + "/gt_depth.pfm", s.left.depth);
  write_image(a.out + "/gt_disparity_color.png", colorize_disparity(s.disparity));
  json j = header(a, cam, "left camera: x right, y down, z forward");
  j["obstacles"] = obstacles_json(scene, s.obstacles);
  write_file(a.out + "/obstacles.json", j.dump(2) + "\n");
  std::cout << "wrote " << a.out
            << "/{left.png,right.png,calib.yaml,gt_disparity.pfm,gt_depth.pfm,"
               "gt_disparity_color.png,obstacles.json}: "
            << scene.obstacles.size() << " obstacles\n";
  return 0;
}

int run_mono(const SynthArgs& a, const SynthScene& scene, const SynthCamera& cam,
             const RenderOptions& ro) {
  const SynthMonoPair p = render_mono_pair(scene, cam, a.seed, MonoOptions(), ro);
  write_image(a.out + "/prev.png", p.prev.image);
  write_image(a.out + "/cur.png", p.cur.image);
  write_tum_trajectory(a.out + "/poses.txt", {p.prev_pose, p.cur_pose});
  write_pfm(a.out + "/gt_depth_prev.pfm", p.prev.depth);
  write_pfm(a.out + "/gt_depth_cur.pfm", p.cur.depth);
  write_camera_intrinsics(a.out + "/intrinsics.yaml", camera_intrinsics(cam));
  json j = header(a, cam, "CUR camera: x right, y down, z forward");
  j["obstacles"] = obstacles_json(scene, p.cur_obstacles);
  j["obstacles_prev"] = obstacles_json(scene, p.prev_obstacles);
  j["step_m"] = (p.cur_pose.p - p.prev_pose.p).norm();
  write_file(a.out + "/obstacles.json", j.dump(2) + "\n");
  std::cout << "wrote " << a.out
            << "/{prev.png,cur.png,poses.txt,gt_depth_prev.pfm,gt_depth_cur.pfm,"
               "intrinsics.yaml,obstacles.json}: step "
            << j["step_m"].get<double>() << " m\n";
  return 0;
}

int run_sequence(const SynthArgs& a, const SynthCamera& cam, const RenderOptions& ro) {
  CourseOptions co;
  co.frames = a.sequence;
  co.fps = a.fps;
  co.speed = a.speed;
  if (a.low_texture) co.low_texture_fraction = 1.0;
  if (a.course == "gap") co.layout = CourseLayout::GapRow;
  const FlightSequence seq(a.seed, cam, co, ro);
  const std::string ext = a.jpeg_quality > 0 ? ".jpg" : ".png";
  const std::vector<int> codec = a.jpeg_quality > 0
                                     ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, a.jpeg_quality}
                                     : std::vector<int>{};
  const std::vector<std::string> dirs =
      a.mono ? std::vector<std::string>{"/frames"} : std::vector<std::string>{"/left", "/right"};
  for (const std::string& d : dirs) ensure_output_dir(a.out + d);
  const auto t0 = std::chrono::steady_clock::now();
  std::string frames_csv = "#timestamp [ns],filename\n";
  for (int i = 0; i < seq.size(); ++i) {
    const std::string stamp = std::to_string(seq.timestamp_ns(i)), name = stamp + ext;
    if (a.mono) {
      write_image(a.out + "/frames/" + name, seq.view(i).image, codec);
    } else {
      const SynthFrame f = seq.frame(i);
      write_image(a.out + "/left/" + name, f.stereo.left.image, codec);
      write_image(a.out + "/right/" + name, f.stereo.right.image, codec);
    }
    frames_csv += stamp + "," + name + "\n";
  }
  write_file(a.out + "/frames.csv", frames_csv);
  write_tum_trajectory(a.out + "/poses.txt", seq.poses());
  if (a.mono)
    write_camera_intrinsics(a.out + "/intrinsics.yaml", camera_intrinsics(cam));
  else
    write_stereo_calibration(a.out + "/calib.yaml", rectified_calibration(cam));
  json course = header(a, cam, "world: the start camera frame, x right, y down, z forward");
  json obstacles = json::array();
  for (const Obstacle& o : seq.scene().obstacles) obstacles.push_back(world_shape(o));
  course["obstacles"] = obstacles;
  course["layout"] = a.course;
  course["goal_m"] = vec(seq.goal());
  if (a.jpeg_quality > 0) course["jpeg_quality"] = a.jpeg_quality;
  course["ground_y_m"] = seq.scene().ground_y;
  course["wall_z_m"] = seq.scene().wall_z;
  course["path"] = {{"x", "A * (1 - cos(2 pi z / period))"},
                    {"amplitude_m", co.weave_amplitude},
                    {"period_m", co.weave_period},
                    {"speed_mps", co.speed},
                    {"fps", co.fps}};
  write_file(a.out + "/course.json", course.dump(2) + "\n");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "wrote " << seq.size() << (a.mono ? " mono frames to " : " stereo frames to ")
            << a.out
            << (a.mono ? "/frames/ with poses.txt, frames.csv, intrinsics.yaml"
                       : "/{left,right}/ with poses.txt, frames.csv, calib.yaml")
            << ", course.json in " << s << " s\n";
  return 0;
}

int run(const SynthArgs& a) {
  const SynthCamera cam = SynthCamera::make(parse_size(a.size), a.focal, a.baseline);
  ensure_output_dir(a.out);
  RenderOptions ro;
  ro.noise_sigma = a.noise;
  ro.noise_seed = a.seed;
  if (a.sequence > 0) return run_sequence(a, cam, ro);
  SceneOptions so;
  so.half_fov_x = 0.9 * std::atan(0.5 * cam.size.width / cam.fx);
  if (a.low_texture) so.low_texture_fraction = 1.0;
  const SynthScene scene = random_scene(a.seed, so);
  return a.mono ? run_mono(a, scene, cam, ro) : run_stereo(a, scene, cam, ro);
}

}  // namespace

void add_synth(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "synth", "Render a synthetic scene with exact ground truth (stereo, mono pair, sequence)");
  auto a = std::make_shared<SynthArgs>();
  cmd->add_option("--out", a->out, "output directory")->required();
  cmd->add_option("--seed", a->seed, "scene seed");
  cmd->add_option("--size", a->size, "image size WxH");
  cmd->add_option("--baseline", a->baseline, "stereo baseline, metres")
      ->check(CLI::Range(0.01, 2.0));
  cmd->add_option("--focal", a->focal, "focal length, pixels")->check(CLI::Range(10.0, 20000.0));
  cmd->add_option("--noise", a->noise,
                  "Gaussian image noise, grey levels (default 1; 0 = exact images)")
      ->check(CLI::Range(0.0, 50.0));
  cmd->add_flag("--low-texture", a->low_texture, "make every obstacle low-texture");
  cmd->add_flag("--mono", a->mono,
                "a moving-camera pair instead of a stereo pair (with --sequence: the left "
                "camera's frames only)");
  cmd->add_option("--sequence", a->sequence, "render a flight of N frames (stereo unless --mono)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--fps", a->fps, "sequence frame rate")->check(CLI::Range(1.0, 1000.0));
  cmd->add_option("--speed", a->speed, "sequence speed, m/s")->check(CLI::Range(0.05, 30.0));
  cmd->add_option("--course", a->course,
                  "sequence course: weave (boxes, poles and frames along a weaving path) or gap "
                  "(a straight approach to a row of boxes with a gap under 2 m and a post "
                  "behind it; course.json gives the goal)")
      ->check(CLI::IsMember({"weave", "gap"}));
  cmd->add_option("--jpeg-quality", a->jpeg_quality,
                  "sequence frames as JPEG of this quality (1..100) instead of PNG")
      ->check(CLI::Range(1, 100));
  cmd->callback([&action, a] {
    parse_size(a->size);  // checked at parse time: exit code 2
    action = [a] { return run(*a); };
  });
}

}  // namespace uav::cli
