// read_course: course.schema.json to a renderable scene; the NED, body and camera frames.
#include "fly_course.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "uav/error.hpp"

namespace uav::cli {

namespace {

using nlohmann::json;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

/// Typed access to the course's fields with errors naming the file and field.
class Fields {
 public:
  explicit Fields(const std::string& path) : path_(path) {}
  [[noreturn]] void bad(const std::string& field, const std::string& why) const {
    throw Error(ErrorCode::InvalidArgument, path_ + ": " + field + ": " + why);
  }
  double number(const json& j, const std::string& field, double lo, double hi,
                bool open_lo = false) const {
    if (!j.is_number()) bad(field, "expected a number");
    const double v = j.get<double>();
    if (!std::isfinite(v) || v < lo || v > hi || (open_lo && v == lo))
      bad(field, "value " + j.dump() + " is outside " + (open_lo ? "(" : "[") + json(lo).dump() +
                     ", " + json(hi).dump() + "]");
    return v;
  }
  Eigen::Vector3d vec3(const json& j, const std::string& field) const {
    if (!j.is_array() || j.size() != 3) bad(field, "expected an array of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i)
      v[i] = number(j[std::size_t(i)], field + "[" + std::to_string(i) + "]", -1e4, 1e4);
    return v;
  }

 private:
  std::string path_;
};

}  // namespace

Eigen::Matrix3d camera_to_body_rotation(double roll_deg, double pitch_deg, double yaw_deg) {
  Eigen::Matrix3d looking_along_x;  // columns: camera x, y, z in the body frame
  looking_along_x << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  const Eigen::Matrix3d mount =
      (Eigen::AngleAxisd(yaw_deg * kDegToRad, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(pitch_deg * kDegToRad, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(roll_deg * kDegToRad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return mount * looking_along_x;
}

Eigen::Isometry3d ned_to_synth(const Eigen::Isometry3d& camera_to_ned) {
  Eigen::Matrix3d P;  // synth (x, y, z) = (E, D, N)
  P << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = P * camera_to_ned.linear();
  T.translation() = P * camera_to_ned.translation();
  return T;
}

SimCourse read_course(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::Io, path + ": cannot read the course file");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw Error(ErrorCode::Io, path + ": not valid JSON (" + e.what() + ")");
  }
  const Fields f(path);
  if (!j.is_object()) f.bad("(top level)", "expected an object");
  if (!j.contains("boxes") || !j["boxes"].is_array()) f.bad("boxes", "expected an array");
  if (!j.contains("camera") || !j["camera"].is_object()) f.bad("camera", "expected an object");
  SimCourse c;
  c.scene.ground_y = 0;
  c.scene.wall_z = std::numeric_limits<double>::infinity();
  c.scene.seed = j.contains("seed") ? unsigned(f.number(j["seed"], "seed", 0, 1e9)) : 1u;
  const double ground_scale_m =
      j.contains("ground") && j["ground"].contains("texture_scale_m")
          ? f.number(j["ground"]["texture_scale_m"], "ground.texture_scale_m", 0, 100, true)
          : 0.05;
  c.scene.background_texture_scale = ground_scale_m / 0.05;
  for (std::size_t i = 0; i < j["boxes"].size(); ++i) {
    const json& b = j["boxes"][i];
    const std::string name = "boxes[" + std::to_string(i) + "]";
    if (!b.is_object()) f.bad(name, "expected an object");
    if (!b.contains("min") || !b.contains("max")) f.bad(name, "needs min and max");
    const Eigen::Vector3d lo = f.vec3(b["min"], name + ".min"),
                          hi = f.vec3(b["max"], name + ".max");
    for (int k = 0; k < 3; ++k)
      if (!(hi[k] > lo[k])) f.bad(name, "max must exceed min on every axis");
    synth::Obstacle o;
    o.id = int(i);
    o.kind = synth::ObstacleKind::Box;
    // Synth frame (E, D, N): width along E, height along D, depth along N; base = underside.
    o.base = Eigen::Vector3d(0.5 * (lo.y() + hi.y()), hi.z(), 0.5 * (lo.x() + hi.x()));
    o.width = hi.y() - lo.y();
    o.height = hi.z() - lo.z();
    o.depth = hi.x() - lo.x();
    const double scale_m =
        b.contains("texture_scale_m")
            ? f.number(b["texture_scale_m"], name + ".texture_scale_m", 0, 100, true)
            : 0.05;
    o.texture_scale = scale_m / 0.05;
    o.texture_seed = c.scene.seed * 131u + unsigned(i);
    if (b.contains("contrast")) o.textured = f.number(b["contrast"], name + ".contrast", 0, 1) > 0;
    c.scene.obstacles.push_back(o);
  }
  const json& cam = j["camera"];
  for (const char* k : {"width", "height", "hfov_deg", "baseline_m"})
    if (!cam.contains(k)) f.bad(std::string("camera.") + k, "missing");
  const int w = int(f.number(cam["width"], "camera.width", 16, 4096));
  const int h = int(f.number(cam["height"], "camera.height", 16, 4096));
  const double hfov = f.number(cam["hfov_deg"], "camera.hfov_deg", 0, 170, true);
  if (hfov >= 170) f.bad("camera.hfov_deg", "must be below 170");
  const double baseline = f.number(cam["baseline_m"], "camera.baseline_m", 0, 10, true);
  const double focal = 0.5 * w / std::tan(0.5 * hfov * kDegToRad);
  c.camera = synth::SynthCamera::make(cv::Size(w, h), focal, baseline);
  const Eigen::Vector3d rpy = cam.contains("mount_rpy_deg")
                                  ? f.vec3(cam["mount_rpy_deg"], "camera.mount_rpy_deg")
                                  : Eigen::Vector3d::Zero();
  c.camera_to_body.linear() = camera_to_body_rotation(rpy[0], rpy[1], rpy[2]);
  if (cam.contains("offset_m"))
    c.camera_to_body.translation() = f.vec3(cam["offset_m"], "camera.offset_m");
  if (cam.contains("noise_sigma"))
    c.noise_sigma = f.number(cam["noise_sigma"], "camera.noise_sigma", 0, 100);
  return c;
}

}  // namespace uav::cli
