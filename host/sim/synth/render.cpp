// render_view / render_stereo: per-pixel ray casting with n x n supersampling, Lambertian
// shading of the procedural textures, ground-truth depth / labels at pixel centres.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "synth/texture.hpp"
#include "synth/tracer.hpp"
#include "uav/error.hpp"
#include "uav/synth.hpp"

namespace uav::synth {

namespace {

constexpr double kSky = 205;  // grey level of rays that hit nothing

void validate(const SynthCamera& c, const RenderOptions& o) {
  if (c.size.width < 1 || c.size.height < 1 || c.size.width > 16384 || c.size.height > 16384)
    throw Error(ErrorCode::InvalidArgument, "synth: camera size must be 1..16384 per side");
  if (!(c.fx > 0) || !(c.fy > 0) || !std::isfinite(c.fx) || !std::isfinite(c.fy))
    throw Error(ErrorCode::InvalidArgument, "synth: camera focal lengths must be > 0");
  if (!std::isfinite(c.cx) || !std::isfinite(c.cy))
    throw Error(ErrorCode::InvalidArgument, "synth: camera principal point must be finite");
  if (!(c.baseline > 0) || !std::isfinite(c.baseline))
    throw Error(ErrorCode::InvalidArgument, "synth: camera baseline must be > 0 metres");
  if (o.supersample < 1 || o.supersample > 4)
    throw Error(ErrorCode::InvalidArgument, "synth: supersample must be 1..4");
  if (!(o.ambient >= 0 && o.ambient <= 1))
    throw Error(ErrorCode::InvalidArgument, "synth: ambient must be in [0, 1]");
  if (!(o.noise_sigma >= 0) || !std::isfinite(o.noise_sigma))
    throw Error(ErrorCode::InvalidArgument, "synth: noise_sigma must be >= 0");
}

int thread_count(const RenderOptions& o) {
  const int hw = int(std::thread::hardware_concurrency());
  return std::clamp(o.threads > 0 ? o.threads : hw, 1, 8);
}

}  // namespace

const char* to_string(ObstacleKind kind) {
  switch (kind) {
    case ObstacleKind::Box:
      return "box";
    case ObstacleKind::Pole:
      return "pole";
    case ObstacleKind::Frame:
      return "frame";
  }
  return "?";
}

Eigen::Isometry3d obstacle_to_world(const Obstacle& o) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(o.yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = o.base;
  return T;
}

SynthCamera SynthCamera::make(cv::Size size, double focal, double baseline) {
  SynthCamera c;
  c.size = size;
  c.fx = c.fy = focal;
  c.cx = (size.width - 1) / 2.0;
  c.cy = (size.height - 1) / 2.0;
  c.baseline = baseline;
  return c;
}

Eigen::Isometry3d SynthCamera::right_pose() const {
  return pose * Eigen::Translation3d(baseline, 0, 0);
}

CameraIntrinsics camera_intrinsics(const SynthCamera& c) {
  CameraIntrinsics k;
  k.K = cv::Matx33d(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  k.image_size = c.size;
  return k;
}

StereoCalibration rectified_calibration(const SynthCamera& c) {
  StereoCalibration s;
  s.left = s.right = camera_intrinsics(c);
  s.T = cv::Vec3d(-c.baseline, 0, 0);
  s.rectified = true;
  s.source = "synthetic rig";
  return s;
}

SynthView render_view(const SynthScene& scene, const SynthCamera& camera,
                      const Eigen::Isometry3d& pose, const RenderOptions& options) {
  validate(camera, options);
  const detail::SceneTracer tracer(scene);
  SynthView v;
  v.camera = camera;
  v.camera.pose = pose;
  const cv::Size size = camera.size;
  cv::Mat shade(size, CV_32FC1);
  v.depth.create(size, CV_32FC1);
  v.labels.create(size, CV_32SC1);
  const Eigen::Matrix3d R = pose.linear();
  const Eigen::Vector3d origin = pose.translation();
  const Eigen::Vector3d light = Eigen::Vector3d(0.35, -1.0, -0.45).normalized();
  const int n = options.supersample;
  const double ambient = options.ambient;

  auto ray = [&](double x, double y) {
    return Eigen::Vector3d(
        R * Eigen::Vector3d((x - camera.cx) / camera.fx, (y - camera.cy) / camera.fy, 1.0));
  };
  auto render_row = [&](int y) {
    float* s = shade.ptr<float>(y);
    float* z = v.depth.ptr<float>(y);
    int* l = v.labels.ptr<int>(y);
    detail::SurfaceHit hit;
    for (int x = 0; x < size.width; ++x) {
      // Ground truth through the pixel centre: the camera-frame z of o + t R d_c is t.
      const bool centre_hit = tracer.trace(origin, ray(x, y), hit);
      z[x] = centre_hit ? float(hit.t) : 0.0f;
      l[x] = hit.label;
      double sum = 0;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const Eigen::Vector3d d = ray(x + (i + 0.5) / n - 0.5, y + (j + 0.5) / n - 0.5);
          if (!tracer.trace(origin, d, hit)) {
            sum += kSky;
            continue;
          }
          const double cosine = std::fabs(hit.normal.dot(d)) / d.norm();
          // Geometric mean of the footprint ellipse axes (z / f and z / (f cos)).
          const double footprint = hit.t / camera.fx / std::sqrt(std::max(cosine, 0.02));
          const double albedo = detail::surface_albedo(hit.u, hit.v, hit.seed, hit.textured,
                                                       hit.albedo, footprint, hit.texture_scale);
          const double lambert = std::max(0.0, hit.normal.dot(light));
          sum += 255.0 * albedo * (ambient + (1.0 - ambient) * lambert);
        }
      s[x] = float(sum / (n * n));
    }
  };
  std::atomic<int> next_row{0};
  auto worker = [&] {
    for (int y; (y = next_row.fetch_add(1)) < size.height;) render_row(y);
  };
  std::vector<std::thread> pool;
  const int threads = std::min(thread_count(options), size.height);
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  if (options.noise_sigma > 0) {
    cv::Mat noise(size, CV_32FC1);
    cv::RNG rng(options.noise_seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, options.noise_sigma);
    shade += noise;
  }
  shade.convertTo(v.image, CV_8U);  // rounds to nearest and saturates
  return v;
}

SynthStereo render_stereo(const SynthScene& scene, const SynthCamera& camera,
                          const RenderOptions& options) {
  SynthStereo s;
  s.left = render_view(scene, camera, camera.pose, options);
  RenderOptions right = options;
  right.noise_seed = options.noise_seed + 0x51u;
  s.right = render_view(scene, camera, camera.right_pose(), right);
  const double fb = camera.fx * camera.baseline;
  auto to_disparity = [fb](const cv::Mat& depth) {
    cv::Mat d(depth.size(), CV_32FC1);
    for (int y = 0; y < depth.rows; ++y) {
      const float* z = depth.ptr<float>(y);
      float* o = d.ptr<float>(y);
      for (int x = 0; x < depth.cols; ++x) o[x] = z[x] > 0 ? float(fb / double(z[x])) : 0.0f;
    }
    return d;
  };
  s.disparity = to_disparity(s.left.depth);
  s.disparity_right = to_disparity(s.right.depth);
  s.obstacles = obstacle_truth(scene, s.left);
  return s;
}

}  // namespace uav::synth
